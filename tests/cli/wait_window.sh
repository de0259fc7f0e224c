# wait_window.sh (sourced by the X11 test scripts): helpers to start the game window and `saccade live`.

# wait_window NAME [PID] returns 0 once a window named NAME exists on $DISPLAY, 1 if none appears
# within 20 s or the process PID (the program that should open it) exits first.
wait_window() {
  local end=$((SECONDS + 20))
  while [ "$SECONDS" -lt "$end" ]; do
    xwininfo -name "$1" >/dev/null 2>&1 && return 0
    if [ -n "${2:-}" ] && ! kill -0 "$2" 2>/dev/null; then break; fi
    sleep 0.05
  done
  xwininfo -name "$1" >/dev/null 2>&1
}

# start_game SEED LOG [ARGS...] starts "$game" rooftop --seed SEED ARGS in the background with its
# stderr in LOG, sets gpid, and waits for its window; if none appears it stops the game and calls
# the caller's fail with the log's tail.
start_game() {
  "$game" rooftop --seed "$1" "${@:3}" 2>"$2" &
  gpid=$!
  wait_window "Saccade rooftop" "$gpid" ||
    { kill "$gpid" 2>/dev/null; fail "the game window did not appear; the game's log: $(tail -n 5 "$2")"; }
}

# wait_live LOG PID waits up to 30 s for `saccade live` (process PID, output in LOG) to report its
# window; returns 1 if it exits or the time runs out first (the callers' own checks then say why).
wait_live() {
  for _ in $(seq 600); do
    grep -q "^live: window" "$1" 2>/dev/null && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.05
  done
  return 1
}
