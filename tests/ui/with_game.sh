#!/usr/bin/env bash
# with_game.sh GAME-PROGRAM CMD...: run under tests/cli/xvfb.sh; starts `GAME-PROGRAM rooftop` (the
# window "Saccade rooftop", 960x320, which takes the input focus when mapped), moves it to (0,900)
# below where the debugger's 1600x900 window opens (no window manager: a covered window captures
# what covers it), then runs CMD and returns its code; the game is stopped afterwards.
set -u
. "$(dirname "$0")/../cli/wait_window.sh"
game="$1"; shift
log=$(mktemp)
"$game" rooftop >/dev/null 2>"$log" &
pid=$!
wait_window "Saccade rooftop" "$pid" ||
  { echo "with_game.sh: the game window did not appear; the game said:" >&2; cat "$log" >&2; kill "$pid"; rm -f "$log"; exit 1; }
rm -f "$log"
xdotool search --name "Saccade rooftop" windowmove 0 900
"$@"
rc=$?
kill "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
exit $rc
