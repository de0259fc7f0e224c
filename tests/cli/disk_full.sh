#!/usr/bin/env bash
# disk_full.sh EXPECT WITH-WINDOW WINDOW-PROGRAM SACCADE: records the test window onto a 1 MiB tmpfs
# until it is full: one clear error line, exit 1, and the recording on the full disk stays readable.
# Needs root (mount); exits 77 (skipped) where mounting is not allowed.
set -u
expect="$1"; with_window="$2"; window_program="$3"; saccade="$4"
dir=$(mktemp -d)
if ! mount -t tmpfs -o size=1m tmpfs "$dir" 2>/dev/null; then
  rmdir "$dir"
  echo "cannot mount a tmpfs here: skipped"
  exit 77
fi
trap 'umount "$dir"; rmdir "$dir"' EXIT
"$expect" 1 "rec.srec: disk full after [0-9]+ frames" - \
  "$(dirname "$0")/xvfb.sh" "$with_window" "$window_program" 30 "$saccade" record --window "Saccade CLI Game" --seconds 20 -o "$dir/rec.srec" || exit 1
"$expect" 0 "no END chunk.*read [0-9]+ intact frames" - "$saccade" export "$dir/rec.srec" --png "$(dirname "$dir")/disk_full_png"
