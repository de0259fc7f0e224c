#!/usr/bin/env bash
# live_double_term.sh SACCADE SACCADE-GAME KEYSTATE WORK: (run inside xvfb.sh) `timeout` and
# supervisors send SIGTERM to a process and then to its whole group, so `saccade live` gets the same
# SIGTERM twice within microseconds. That is one stop request, not a second Ctrl-C: live ends
# normally (exit 0, its summary and --json written, no key down). Before, the duplicate counted as a
# second Ctrl-C and killed it by the signal: no summary, no JSON.
set -u
. "$(dirname "$0")/wait_window.sh"
saccade="$1"; game="$2"; keystate="$3"; work="$4"
fail() { echo "FAIL: $*"; cat "$work/live.log" 2>/dev/null; exit 1; }
rm -rf "$work"; mkdir -p "$work"
start_game 3 "$work/game.log"
trap 'kill "$gpid" 2>/dev/null' EXIT
"$saccade" live --window "Saccade rooftop" --agent rooftop --seconds 120 --json "$work/live.json" >"$work/live.log" 2>&1 &
lpid=$!
wait_live "$work/live.log" "$lpid"
sleep 2
kill -TERM "$lpid"; kill -TERM "$lpid"
wait "$lpid"; rc=$?
[ "$rc" = 0 ] || fail "live exited $rc after one SIGTERM delivered twice"
grep -q "^live: .* frames in" "$work/live.log" || fail "no summary line"
jq -e '.frames > 0' "$work/live.json" >/dev/null || fail "no --json result"
"$keystate" >"$work/keys.txt" || fail "a key is still down: $(cat "$work/keys.txt")"
echo "one SIGTERM delivered twice: exit 0, summary and JSON written, no key down"
