#!/usr/bin/env bash
# xvfb.sh CMD...: runs CMD with DISPLAY set to a private Xvfb (1280x800x24, or $XVFB_SCREEN) that it starts and stops.
# Replaces `xvfb-run -a`, whose display pick and temp-dir clean-up race when CTest runs tests in parallel.
set -u
fifo=$(mktemp -u)
mkfifo "$fifo"
Xvfb -displayfd 3 -screen 0 "${XVFB_SCREEN:-1280x800x24}" -nolisten tcp 3>"$fifo" 2>/dev/null &
xvfb=$!
read -r number <"$fifo"
rm -f "$fifo"
[ -n "$number" ] || { echo "xvfb.sh: Xvfb did not start" >&2; exit 1; }
# Accepting connections? (seen under ctest -j: the first client could not connect yet)
ready=
for _ in $(seq 400); do xwininfo -root -display ":$number" >/dev/null 2>&1 && { ready=1; break; }; sleep 0.05; done
[ -n "$ready" ] || { echo "xvfb.sh: Xvfb :$number does not accept connections" >&2; kill "$xvfb"; exit 1; }
DISPLAY=":$number" "$@"
rc=$?
kill "$xvfb" 2>/dev/null
wait "$xvfb" 2>/dev/null
exit $rc
