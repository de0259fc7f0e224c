#!/usr/bin/env bash
# live_disk_full.sh SACCADE SACCADE-GAME KEYSTATE: `saccade live --record` onto a 256 KiB tmpfs (under
# xvfb.sh): when the disk fills, one clear error line, exit 1, no key left down, and the recording on
# the full disk reads back up to its last complete frame. Needs root (mount); exits 77 (skipped) else.
set -u
. "$(dirname "$0")/wait_window.sh"
saccade="$1"; game="$2"; keystate="$3"
dir=$(mktemp -d)
if ! mount -t tmpfs -o size=256k tmpfs "$dir" 2>/dev/null; then
  rmdir "$dir"; echo "cannot mount a tmpfs here: skipped"; exit 77
fi
log=$(mktemp); gamelog=$(mktemp)
gpid=
trap 'kill $gpid 2>/dev/null; wait $gpid 2>/dev/null; umount "$dir"; rmdir "$dir"; rm -f "$log" "$gamelog"' EXIT
fail() { echo "FAIL: $*"; cat "$log"; exit 1; }
start_game 5 "$gamelog"
timeout 80 "$saccade" live --window "Saccade rooftop" --agent rooftop --seconds 70 --record "$dir/rec.srec" >"$log" 2>&1
rc=$?
[ "$rc" = 1 ] || fail "live exited $rc (expected 1: disk full)"
[ "$(grep -c '^saccade: error:' "$log")" = 1 ] || fail "expected one error line"
grep -qE "^saccade: error: .*rec.srec: disk full after [0-9]+ frames" "$log" || fail "no disk-full line"
"$keystate" >/dev/null || fail "a key is still down after the disk filled"
out=$("$saccade" export "$dir/rec.srec" --hashes /dev/null 2>&1) || fail "export: $out"
echo "$out" | grep -qE "no END chunk.*read [0-9]+ intact frames" || fail "export of the full-disk recording: $out"
grep "^saccade: error:" "$log"
echo "$out"
