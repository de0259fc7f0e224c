#!/usr/bin/env bash
# make_cnn_fixtures.sh DIR: writes broken CNN inputs for the CLI tests: a text file posing as
# weights/patches, weights with a mismatched shape (conv1 maps 6), a truncated weights header, and
# a version 2 file whose parameter count does not fit its map counts.
set -eu
dir="$1"
mkdir -p "$dir"
printf 'this is text, not CNN weights\n' >"$dir/garbage.bin"
# magic SCNN, version 1, shape {30, 6, 5, 4, 4, 2, 4, 858}, then zeros to the full file size.
{ printf 'SCNN\001\000\000\000\036\000\000\000\006\000\000\000\005\000\000\000\004\000\000\000'
  printf '\004\000\000\000\002\000\000\000\004\000\000\000\132\003\000\000'
  head -c 3444 /dev/zero; } >"$dir/wrong_shape.bin"
printf 'SCNN\001\000\000\000\036\000' >"$dir/truncated.bin"
# version 2 (free map counts), shape {30, 10, 5, 8, 4, 2, 4, 858}: the parameter count is not 10/8's 2352.
{ printf 'SCNN\002\000\000\000\036\000\000\000\012\000\000\000\005\000\000\000\010\000\000\000'
  printf '\004\000\000\000\002\000\000\000\004\000\000\000\132\003\000\000'
  head -c 3444 /dev/zero; } >"$dir/wrong_count_v2.bin"
