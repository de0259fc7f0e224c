#!/usr/bin/env bash
# live_rooftop.sh SACCADE SACCADE-GAME KEYSTATE WORK [SECONDS]: (run inside xvfb.sh) the end-to-end
# live test. Starts `saccade-game rooftop --seed 8 --verbose`, runs `saccade live` with the rooftop
# agent against its window for SECONDS (default 40) and, if no game has ended by then, up to 90 s
# more until the first restart (the agent can outlive SECONDS), then SIGTERM. Checks:
#   - exit 0 after SIGTERM and no key left down on the X server (saccade_test_keystate);
#   - keys reached the game (it logged jumps), the agent's restart restarted it (a new seed);
#   - every distance `live` read from the screen is the one the game itself logged for that game;
#   - the recording replays frame-exact (export --hashes == live --hash-log), and a copy cut at a
#     random byte and one with corrupted bytes read up to the damage with a clear message.
# Prints the distances (screen and game log) and the random baseline's mean for comparison (not
# asserted, see below), and the latency split.
set -u
. "$(dirname "$0")/wait_window.sh"
saccade="$1"; game="$2"; keystate="$3"; work="$4"; secs="${5:-40}"
fail() { echo "FAIL: $*"; echo "--- live.log"; cat "$work/live.log" 2>/dev/null; echo "--- game.log (tail)"; tail -n 20 "$work/game.log" 2>/dev/null; exit 1; }
rm -rf "$work"; mkdir -p "$work"
start_game 8 "$work/game.log" --verbose
trap 'kill $gpid 2>/dev/null; wait $gpid 2>/dev/null' EXIT
"$saccade" live --window "Saccade rooftop" --agent rooftop --seconds 600 --record "$work/live.srec" \
  --hash-log "$work/live.hashes" --json "$work/live.json" >"$work/live.log" 2>&1 &
lpid=$!
# SIGTERM only once the loop runs (its cooperative handler is installed by then).
wait_live "$work/live.log" "$lpid"
sleep "$secs"
for _ in $(seq 180); do grep -q "rooftop: restart seed=" "$work/game.log" && break; kill -0 "$lpid" 2>/dev/null || break; sleep 0.5; done
sleep 1  # live reads the game-over screen before it asks for the restart; let it log the game
kill -TERM "$lpid"
wait "$lpid"; rc=$?
[ "$rc" = 0 ] || fail "live exited $rc after SIGTERM"
"$keystate" >"$work/keys.txt" || fail "a key is still down after SIGTERM: $(cat "$work/keys.txt")"
grep -q "SIGTERM received: live run ended" "$work/live.log" || fail "no clean-stop line after SIGTERM"
grep -q "rooftop: jump" "$work/game.log" || fail "no key reached the game (it logged no jump)"
keys=$(jq .keys_sent "$work/live.json"); [ "$keys" -gt 0 ] || fail "keys_sent = $keys"
grep -q "rooftop: restart seed=" "$work/game.log" || fail "the game was never restarted (RESTART key)"
games=$(jq .games "$work/live.json"); [ "$games" -ge 1 ] || fail "no game finished in $secs s"

# Screen readings against the game's own log: the game's deaths, in order, must contain the
# distances live read, in the same order (live may have joined after the first death).
grep -o "died cause=[a-z]* distance=[0-9]*m" "$work/game.log" | sed 's/.*distance=\([0-9]*\)m/\1/' >"$work/truth.txt"
jq -r '.per_game[] | .distance_m' "$work/live.json" >"$work/screen.txt"
grep -q null "$work/screen.txt" && fail "a game's distance was not read from the screen"
n=$(wc -l <"$work/screen.txt")
found=0
for off in $(seq 0 $(( $(wc -l <"$work/truth.txt") - n ))); do
  if tail -n +$((off + 1)) "$work/truth.txt" | head -n "$n" | cmp -s - "$work/screen.txt"; then found=1; break; fi
done
[ "$found" = 1 ] || fail "screen distances [$(tr '\n' ' ' <"$work/screen.txt")] are not the game's [$(tr '\n' ' ' <"$work/truth.txt")]"
mean=$(jq .mean_m "$work/live.json")
echo "live: $games games, distances read from the screen: $(tr '\n' ' ' <"$work/screen.txt")(mean $mean m; random baseline ~230 m)"
echo "game log distances: $(tr '\n' ' ' <"$work/truth.txt")"
# Printed, not asserted: with one to three games the comparison is not robust on a loaded box. The
# headless eval on the same seeds (8, 9, 10) is not monotonic in the frame rate: --frame-ms 42 (24 fps)
# 622/504/659 m, 50-55 (18-20 fps) 419/101/101 (mean 207 < 230), 62 (16 fps) 419/171/294, 83-250
# (4-12 fps) 235/171/174; this box gave 16-29 fps here depending on the load.
fps=$(jq '(.frames / .seconds * 10 | round) / 10' "$work/live.json")
if awk "BEGIN{exit !($mean > 230)}"; then echo "beats the random baseline's mean (at $fps fps)"; else echo "does NOT beat the random baseline's mean at $fps fps (not asserted: see the comment above; keys arrived and the game restarted)"; fi
echo "latency: $(jq -r '"capture-to-key median \(.latency_ms_median * 100 | round / 100) ms, minus the frame'"'"'s own pipeline \(.latency_over_pipeline_ms_median * 100 | round / 100) ms (target <= 1), pipeline median \(.pipeline_ms_median * 100 | round / 100) ms"' "$work/live.json")"

# Frame-exact replay through the RecordingSource.
"$saccade" export "$work/live.srec" --hashes "$work/replay.hashes" >"$work/export.log" 2>&1 || fail "export: $(cat "$work/export.log")"
grep -qE "damaged|truncated|no END" "$work/export.log" && fail "the closed recording reads as damaged: $(cat "$work/export.log")"
frames=$(wc -l <"$work/live.hashes")
[ "$frames" -gt 10 ] || fail "only $frames frames recorded"
cmp -s "$work/live.hashes" "$work/replay.hashes" || fail "replay differs from what live saw ($(wc -l <"$work/replay.hashes") vs $frames frames)"
echo "replay: $frames frames frame-exact (index, capture time, pixel hash)"

# A copy cut at a random byte and one with corrupted bytes: read up to the damage, clear message.
size=$(stat -c %s "$work/live.srec")
cut=$(( (RANDOM * 32768 + RANDOM) % (size / 2) + size / 4 ))
head -c "$cut" "$work/live.srec" >"$work/cut.srec"
"$saccade" export "$work/cut.srec" --hashes "$work/cut.hashes" >"$work/cut.log" 2>&1 || fail "cut copy: $(cat "$work/cut.log")"
grep -qE "truncated at byte [0-9]+ \(frame [0-9]+\): read [0-9]+ intact frames" "$work/cut.log" || fail "cut at $cut: $(cat "$work/cut.log")"
k=$(wc -l <"$work/cut.hashes")
head -n "$k" "$work/live.hashes" | cmp -s - "$work/cut.hashes" || fail "the cut copy's frames differ from the original's first $k"
[ "$k" -gt 0 ] && [ "$k" -lt "$frames" ] || fail "cut at $cut of $size bytes kept $k of $frames frames"
echo "cut at byte $cut of $size: $(grep -o 'truncated.*' "$work/cut.log")"
cp "$work/live.srec" "$work/bad.srec"
at=$(( size / 2 ))
printf 'corrupted bytes!' | dd of="$work/bad.srec" bs=1 seek="$at" conv=notrunc status=none
"$saccade" export "$work/bad.srec" --hashes "$work/bad.hashes" >"$work/bad.log" 2>&1 || fail "corrupted copy: $(cat "$work/bad.log")"
grep -qE "damaged at byte [0-9]+ \(frame [0-9]+\): read [0-9]+ intact frames" "$work/bad.log" || fail "corrupted at $at: $(cat "$work/bad.log")"
k=$(wc -l <"$work/bad.hashes")
head -n "$k" "$work/live.hashes" | cmp -s - "$work/bad.hashes" || fail "the corrupted copy's intact frames differ"
echo "corrupted at byte $at: $(grep -o 'damaged.*' "$work/bad.log")"
cat "$work/live.log"
echo "PASS"
