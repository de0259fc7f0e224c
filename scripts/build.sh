#!/usr/bin/env bash
# Configures (once) and builds Saccade into build/ with Ninja. BUILD_TYPE=Debug|Release (default Release).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/deps.sh"
type="${BUILD_TYPE:-Release}"
werror=OFF
[ "${CI:-}" = "true" ] && werror=ON
if [ ! -f "$root/build/build.ninja" ] || ! grep -q "CMAKE_BUILD_TYPE:STRING=$type" "$root/build/CMakeCache.txt" 2>/dev/null; then
  cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE="$type" -DSACCADE_WERROR="$werror" >/dev/null
fi
cmake --build "$root/build" -j "$(nproc)"
