#!/usr/bin/env bash
# headless_autoplay.sh SACCADE: the main job without a display (`./run` on a server): the debugger
# command with no DISPLAY plays games headless and reports each game's distance as it goes, so a
# long game under the full pipeline is never minutes of silence. Cheap vision settings keep the
# test short; the agent's decisions come from the frame's pixels either way.
set -u
saccade="$1"
log=$(mktemp)
trap 'kill "$pid" 2>/dev/null; wait "$pid" 2>/dev/null; rm -f "$log"' EXIT
env -u DISPLAY "$saccade" --headless-games 2 --set cnn.max_samples=1 --set salient.max_points=1 --set aim.scale=0.1 \
  >"$log" 2>&1 &
pid=$!
# Either the progress line, or game 1 ended (with its score line) before 30 s of play.
progress="^game 1  \.\.\. [0-9]+ m after 30 s of play$|^game 1  seed 1  [0-9]+ m"
for _ in $(seq 1800); do  # up to 180 s for 30 s of play on a loaded box
  grep -qE "$progress" "$log" && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
cat "$log"
grep -q "^saccade: no DISPLAY: headless autoplay of 2 games" "$log" || { echo "FAIL: no headless banner"; exit 1; }
grep -qE "$progress" "$log" ||
  { echo "FAIL: no progress or score line for game 1"; exit 1; }
grep -q "error" "$log" && { echo "FAIL: an error was printed"; exit 1; }
echo "ok"
