#!/usr/bin/env bash
# eval_vision_off.sh SACCADE GAMES CAP: `eval --vision off` (no pipeline) plays the same rooftop games
# as the full pipeline — the plugin's defaults decide on the frame's pixels — so fast sweeps with it
# report the agent's true distances. Compares distance, cause, jumps and mean press per game.
set -eu
saccade="$1"; games="$2"; cap="$3"
run() { timeout 900 "$saccade" eval --game rooftop --agent rooftop --backend cpu --games "$games" --seed 3 --cap-m "$cap" \
  --set cnn.max_samples=1 --set salient.max_points=1 --set aim.scale=0.1 "$@" 2>/dev/null |
  awk '/^seed /{print "seed", $2, $4 "m", $7, "jumps", $12, "press_ms", $14}'; }
full="$(run)"; off="$(run --vision off)"
[ -n "$full" ] || { echo "FAIL: no per-game lines"; exit 1; }
[ "$full" = "$off" ] || { echo "FAIL: --vision off differs"; echo "full: $full"; echo "off:  $off"; exit 1; }
echo "same games: $full"
