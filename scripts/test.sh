#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# One command: install dependencies, configure, build and run the whole test suite (ctest).
#   scripts/test.sh                 # Release build in build/
#   BUILD_DIR=... BUILD_TYPE=... scripts/test.sh
#   SANITIZE=address,undefined scripts/test.sh   # ASan + UBSan build in build-asan/
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
BUILD_TYPE="${BUILD_TYPE:-Release}"
SANITIZE="${SANITIZE:-}"
EXTRA=()
if [ -n "$SANITIZE" ]; then
  BUILD_DIR="${BUILD_DIR:-$root/build-sanitize}"
  BUILD_TYPE=RelWithDebInfo
  EXTRA=(-DVPPROX_BUILD_BENCH=OFF)   # timings mean nothing under sanitizers; saves CI time
else
  BUILD_DIR="${BUILD_DIR:-$root/build}"
fi
JOBS="${JOBS:-$(nproc)}"
cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE="$BUILD_TYPE" -DVPPROX_SANITIZE="$SANITIZE" "${EXTRA[@]}"
cmake --build "$BUILD_DIR" -j "$JOBS"
ctest --test-dir "$BUILD_DIR" --output-on-failure -j "$JOBS" ${CTEST_ARGS:-}
