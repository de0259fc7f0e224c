# wait_window.sh (sourced by the X11 test scripts): wait_window NAME returns 0 once a window named
# NAME exists on $DISPLAY, 1 if none appears within 10 s.
wait_window() {
  for _ in $(seq 200); do xwininfo -name "$1" >/dev/null 2>&1 && return 0; sleep 0.05; done
  xwininfo -name "$1" >/dev/null 2>&1
}
