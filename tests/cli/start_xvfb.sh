# start_xvfb.sh (sourced by xvfb.sh and live_lost_server.sh): start_xvfb [SCREEN] starts a private
# Xvfb (a free display number, by -displayfd), waits until it accepts connections and sets
# XVFB_PID and XVFB_DISPLAY; returns 1 with a message if it does not start or never accepts.
# -noreset: without it the server resets when its last client leaves, and a client connecting just
# after the readiness probe disconnected was refused ("cannot open X display", seen under ctest -j).
start_xvfb() {
  local fifo number ready=
  fifo=$(mktemp -u)
  mkfifo "$fifo"
  Xvfb -displayfd 3 -screen 0 "${1:-1280x800x24}" -nolisten tcp -noreset 3>"$fifo" 2>/dev/null &
  XVFB_PID=$!
  read -r number <"$fifo"
  rm -f "$fifo"
  [ -n "$number" ] || { echo "start_xvfb: Xvfb did not start" >&2; return 1; }
  XVFB_DISPLAY=":$number"
  for _ in $(seq 400); do xwininfo -root -display "$XVFB_DISPLAY" >/dev/null 2>&1 && { ready=1; break; }; sleep 0.05; done
  [ -n "$ready" ] || { echo "start_xvfb: Xvfb $XVFB_DISPLAY does not accept connections" >&2; kill "$XVFB_PID"; return 1; }
}
