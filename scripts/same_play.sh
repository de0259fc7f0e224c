#!/usr/bin/env bash
# same_play.sh BASE NEW [GAMES] [SEED] [CAP_M]: do two saccade binaries (each with its build's lib/
# agent plugin) play the rooftop agent identically? Runs `eval --vision off` with both (defaults: 10
# games from seed 1, cap 2000 m) and compares per game the distance, cause, jumps and mean press
# (full precision), the press-duration histogram, and the per-frame trace (the agent's notepad:
# runner, roofs, obstacle, speed, plan and press duration; the key events of every frame). Prints
# "same play" or the first difference; exit 0 when identical, 1 otherwise. For speed work on the
# agent SDK that must not change a decision (prints both runs' agent CPU per frame too).
set -euo pipefail
base="$1"; new="$2"; games="${3:-10}"; seed="${4:-1}"; cap="${5:-2000}"
dir="$(mktemp -d)"; trap 'rm -rf "$dir"' EXIT
run() {  # run NAME BINARY
  "$2" eval --game rooftop --agent rooftop --backend cpu --vision off --games "$games" --seed "$seed" --cap-m "$cap" \
    --json "$dir/$1.json" --trace "$dir/$1.trace" > "$dir/$1.out" 2>&1 || { cat "$dir/$1.out"; exit 1; }
}
run base "$base" & pb=$!
run new "$new" & pn=$!
wait "$pb"; wait "$pn"
summary() { jq -S '{per_game, press_histogram_20ms}' "$dir/$1.json"; }
if ! diff <(summary base) <(summary new) > "$dir/diff.txt"; then echo "DIFFERENT results:"; head -20 "$dir/diff.txt"; exit 1; fi
# The trace under the virtual clock has no timing field; the physics file's path names the checkout.
frames() { jq -c 'del(.notes.physics)' "$dir/$1.trace"; }
if ! cmp -s <(frames base) <(frames new); then
  echo "DIFFERENT traces; first differing frame:"
  diff <(frames base) <(frames new) | head -4 | cut -c1-600 || true  # head closes the pipe early
  exit 1
fi
jq -r '.per_game[] | "seed \(.seed) \(.distance_m) m \(.cause) jumps \(.jumps) press_ms_mean \(.press_ms_mean)"' "$dir/new.json"
echo "frames compared: $(wc -l < "$dir/new.trace")"
grep -h "agent CPU" "$dir/base.out" | sed 's/^/base: /'
grep -h "agent CPU" "$dir/new.out" | sed 's/^/new:  /'
echo "same play"
