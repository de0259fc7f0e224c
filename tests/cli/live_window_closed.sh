#!/usr/bin/env bash
# live_window_closed.sh SACCADE SACCADE-GAME KEYSTATE WORK: (run inside xvfb.sh) `saccade live` plays
# the rooftop window, the game quits after a few seconds: live says so in one line, exits 0, no key
# is left down, and its recording is complete (closed normally, no damage message on export).
set -u
. "$(dirname "$0")/wait_window.sh"
saccade="$1"; game="$2"; keystate="$3"; work="$4"
fail() { echo "FAIL: $*"; cat "$work/live.log" 2>/dev/null; exit 1; }
rm -rf "$work"; mkdir -p "$work"
start_game 3 "$work/game.log"
"$saccade" live --window "Saccade rooftop" --agent rooftop --seconds 120 --record "$work/closed.srec" >"$work/live.log" 2>&1 &
lpid=$!
wait_live "$work/live.log" "$lpid"
sleep 3
kill -TERM "$gpid"; wait "$gpid"
for _ in $(seq 200); do kill -0 "$lpid" 2>/dev/null || break; sleep 0.05; done
kill -0 "$lpid" 2>/dev/null && { kill -KILL "$lpid"; fail "live still runs 10 s after the window closed"; }
wait "$lpid"; rc=$?
[ "$rc" = 0 ] || fail "live exited $rc when the window closed"
grep -qE "'Saccade rooftop' was closed: live run ended" "$work/live.log" || fail "no 'was closed' line"
"$keystate" >"$work/keys.txt" || fail "a key is still down: $(cat "$work/keys.txt")"
"$saccade" export "$work/closed.srec" --hashes "$work/closed.hashes" >"$work/export.log" 2>&1 || fail "export: $(cat "$work/export.log")"
grep -qE "damaged|truncated|no END" "$work/export.log" && fail "recording damaged: $(cat "$work/export.log")"
grep -o "saccade: .*was closed.*" "$work/live.log"
echo "window closed: exit 0, no key down, recording intact: $(cat "$work/export.log")"
