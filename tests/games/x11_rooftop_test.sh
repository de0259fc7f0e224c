#!/bin/sh
# Under Xvfb (run by tests/cli/xvfb.sh from CTest): saccade-game rooftop starts, takes an XTest key (the
# runner jumps), and exits with status 0 on SIGTERM. Usage: x11_rooftop_test.sh path/to/saccade-game
set -u
GAME="$1"
LOG=$(mktemp)
trap 'rm -f "$LOG"' EXIT
"$GAME" rooftop --seed 1 --verbose 2>"$LOG" &
PID=$!
WIN=$(timeout 10 xdotool search --sync --name rooftop | head -n 1)
if [ -z "$WIN" ]; then echo "FAIL: no window named rooftop"; kill "$PID"; exit 1; fi
xdotool windowfocus --sync "$WIN" 2>/dev/null || xdotool windowfocus "$WIN"
sleep 0.5
xdotool keydown x; sleep 0.2; xdotool keyup x
sleep 0.5
kill -TERM "$PID"
wait "$PID"
RC=$?
cat "$LOG"
if ! grep -q "rooftop: jump" "$LOG"; then echo "FAIL: the runner did not jump on the XTest key"; exit 1; fi
if [ "$RC" -ne 0 ]; then echo "FAIL: exit status $RC after SIGTERM"; exit 1; fi
echo "PASS"
