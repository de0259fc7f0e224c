# wait_window.sh (sourced by the X11 test scripts): wait_window NAME [PID] returns 0 once a window
# named NAME exists on $DISPLAY, 1 if none appears within 20 s or the process PID (the program that
# should open it) exits first.
wait_window() {
  local end=$((SECONDS + 20))
  while [ "$SECONDS" -lt "$end" ]; do
    xwininfo -name "$1" >/dev/null 2>&1 && return 0
    if [ -n "${2:-}" ] && ! kill -0 "$2" 2>/dev/null; then break; fi
    sleep 0.05
  done
  xwininfo -name "$1" >/dev/null 2>&1
}
