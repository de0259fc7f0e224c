#!/usr/bin/env bash
# xvfb.sh CMD...: runs CMD with DISPLAY set to a private Xvfb (1280x800x24, or $XVFB_SCREEN) that it starts and stops.
# Replaces `xvfb-run -a`, whose display pick and temp-dir clean-up race when CTest runs tests in parallel.
set -u
. "$(dirname "$0")/start_xvfb.sh"
start_xvfb "${XVFB_SCREEN:-1280x800x24}" || exit 1
DISPLAY="$XVFB_DISPLAY" "$@"
rc=$?
kill "$XVFB_PID" 2>/dev/null
wait "$XVFB_PID" 2>/dev/null
exit $rc
