#!/usr/bin/env bash
# with_window.sh WINDOW-PROGRAM SECONDS CMD...: run under xvfb.sh; opens the test window
# "Saccade CLI Game" (320x120) for SECONDS, waits until it is mapped, then runs CMD and returns its code.
set -u
window_program="$1"; secs="$2"; shift 2
"$window_program" "Saccade CLI Game" 320 120 "$secs" >/dev/null &
win=$!
for _ in $(seq 200); do xwininfo -name "Saccade CLI Game" >/dev/null 2>&1 && break; sleep 0.05; done
"$@"
rc=$?
kill "$win" 2>/dev/null
wait "$win" 2>/dev/null
exit $rc
