#!/usr/bin/env bash
# live_focus_panic.sh SACCADE SACCADE-GAME WINDOW-PROGRAM KEYSTATE: (run inside xvfb.sh) the autopilot
# stops, with every key released and exit 0, (1) when another window takes the input focus and
# (2) when the panic key F12 is pressed.
set -u
. "$(dirname "$0")/wait_window.sh"
saccade="$1"; game="$2"; window_program="$3"; keystate="$4"
log=$(mktemp); gamelog=$(mktemp)
gpid=; tpid=
trap 'kill $gpid $tpid 2>/dev/null; wait 2>/dev/null; rm -f "$log" "$gamelog"' EXIT
fail() { echo "FAIL: $*"; cat "$log"; exit 1; }
start_game 1 "$gamelog"
# run_until WHAT ACTION...: starts live, waits until it plays, runs ACTION, expects a clean stop naming WHAT.
run_until() {
  what="$1"; shift
  xdotool search --name "Saccade rooftop" windowfocus
  "$saccade" live --window "Saccade rooftop" --seconds 60 >"$log" 2>&1 &
  lpid=$!
  wait_live "$log" "$lpid"
  sleep 1
  "$@"
  for _ in $(seq 200); do kill -0 "$lpid" 2>/dev/null || break; sleep 0.05; done
  kill -0 "$lpid" 2>/dev/null && { kill -KILL "$lpid"; fail "live still runs 10 s after: $what"; }
  wait "$lpid"; rc=$?
  [ "$rc" = 0 ] || fail "live exited $rc after: $what"
  grep -q "autopilot stopped: .*$what.*: live run ended" "$log" || fail "no stop line naming '$what'"
  "$keystate" >/dev/null || fail "a key is still down after: $what"
  grep "live run ended" "$log"
}
"$window_program" "Other Window" 200 100 60 >/dev/null &
tpid=$!
for _ in $(seq 200); do xwininfo -name "Other Window" >/dev/null 2>&1 && break; sleep 0.05; done
run_until "lost the input focus" xdotool search --name "Other Window" windowfocus
run_until "panic key F12 pressed" xdotool key F12
echo "PASS"
