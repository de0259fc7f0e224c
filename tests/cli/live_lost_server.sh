#!/usr/bin/env bash
# live_lost_server.sh SACCADE SACCADE-GAME: `saccade live --record` on a private Xvfb that is killed
# (SIGKILL: a crashed server) mid-run: one error line naming the lost connection, exit 1, and the
# recording closed normally (export reads it without a damage message).
set -u
. "$(dirname "$0")/wait_window.sh"
. "$(dirname "$0")/start_xvfb.sh"
saccade="$1"; game="$2"
dir=$(mktemp -d)
start_xvfb || exit 1
xvfb=$XVFB_PID
export DISPLAY="$XVFB_DISPLAY"
trap 'kill $xvfb $gpid 2>/dev/null; wait $xvfb $gpid 2>/dev/null; rm -rf "$dir"' EXIT
fail() { echo "FAIL: $*"; cat "$dir/live.log"; exit 1; }
start_game 2 "$dir/game.log"
"$saccade" live --window "Saccade rooftop" --record "$dir/rec.srec" >"$dir/live.log" 2>&1 &
lpid=$!
wait_live "$dir/live.log" "$lpid"
sleep 2
kill -KILL "$xvfb"
wait "$xvfb" 2>/dev/null
# The killed server leaves its lock file and socket behind; they are left for the next Xvfb on that
# number to replace (it checks the lock's pid). Removing them here raced with a parallel test whose
# new server had just taken the same number (its socket vanished: "cannot open X display").
wait "$lpid"; rc=$?
[ "$rc" = 1 ] || fail "live exited $rc after the X server died (expected 1)"
[ "$(grep -c '^saccade: error:' "$dir/live.log")" = 1 ] || fail "expected one error line"
grep -q "^saccade: error: lost the connection to X display" "$dir/live.log" || fail "no lost-connection line"
out=$("$saccade" export "$dir/rec.srec" --hashes /dev/null 2>&1) || fail "export: $out"
echo "$out" | grep -qE "damaged|truncated|no END" && fail "recording damaged: $out"
grep "^saccade: error:" "$dir/live.log"
echo "recording intact: $out"
