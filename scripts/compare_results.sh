#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Reruns the shipped results with the current build and compares them byte for byte with a
# baseline folder: the 16 case CSVs and summary.csv of `vpprox_case --all -c config/paper.yaml`,
# and points.csv of the four kinematic sweeps of config/sweeps/ (theta, extrinsics_vs_theta,
# scale, initial_pose). A refactor that keeps results leaves every file identical.
#   scripts/compare_results.sh BASELINE_DIR
#   BUILD_DIR=build JOBS=2 KEEP=1 scripts/compare_results.sh BASELINE_DIR   # KEEP: keep the new outputs
#   NO_BUILD=1 scripts/compare_results.sh BASELINE_DIR                      # use the build as it is
# BASELINE_DIR holds cases/<run>.csv, cases/summary.csv and sweeps/<name>/points.csv (made by the
# same commands from the commit the comparison is against). Prints one verdict per file (same,
# DIFFERS, missing) and exits 0 when every file is the same, 1 when one differs or is missing,
# 2 on bad usage or a run that fails.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
if [ $# -ne 1 ] || [ ! -d "$1" ]; then
  echo "usage: scripts/compare_results.sh BASELINE_DIR (a folder with cases/ and sweeps/<name>/points.csv)" >&2
  exit 2
fi
base="$(cd "$1" && pwd)"
[ -d "$base/cases" ] || { echo "compare_results.sh: $base/cases: no such folder" >&2; exit 2; }
BUILD_DIR="$(cd "${BUILD_DIR:-$root/build}" 2> /dev/null && pwd)" ||
  { echo "compare_results.sh: no build folder ${BUILD_DIR:-$root/build}" >&2; exit 2; }
JOBS="${JOBS:-$(nproc)}"
sweeps=(theta extrinsics_vs_theta scale initial_pose)

if [ "${NO_BUILD:-0}" != 1 ]; then
  cmake --build "$BUILD_DIR" -j "$JOBS" --target vpprox_case vpprox_sweep > /dev/null ||
    { echo "compare_results.sh: the build in $BUILD_DIR failed" >&2; exit 2; }
fi
for exe in vpprox_case vpprox_sweep; do
  [ -x "$BUILD_DIR/apps/$exe" ] || { echo "compare_results.sh: $BUILD_DIR/apps/$exe: not built" >&2; exit 2; }
done

out="$(mktemp -d "${TMPDIR:-/tmp}/compare_results.XXXXXX")"
if [ "${KEEP:-0}" = 1 ]; then echo "compare_results.sh: new outputs in $out"; else trap 'rm -rf "$out"' EXIT; fi

# Run from the source root with relative input names, as the baseline was made: the sweeps'
# messages quote the configuration's name (e.g. "config/paper.yaml: sensor 2 of array ...").
cd "$root"
# The cases: exit 0 means every run finished, whatever its status.
"$BUILD_DIR/apps/vpprox_case" --all -c config/paper.yaml -o "$out/cases" -q -j "$JOBS" ||
  { echo "compare_results.sh: vpprox_case --all failed (exit $?)" >&2; exit 2; }
for n in "${sweeps[@]}"; do
  "$BUILD_DIR/apps/vpprox_sweep" -c config/paper.yaml -s "config/sweeps/$n.yaml" -o "$out/sweeps/$n" \
    -q --jobs "$JOBS" > /dev/null ||
    { echo "compare_results.sh: vpprox_sweep $n failed (exit $?)" >&2; exit 2; }
done

status=0
verdict() {  # verdict <label> <baseline file> <new file>
  if [ ! -f "$2" ]; then
    echo "missing   $1 (not in the baseline)"
    status=1
  elif [ ! -f "$3" ]; then
    echo "missing   $1 (not written by this build)"
    status=1
  elif cmp -s "$2" "$3"; then
    echo "same      $1"
  else
    echo "DIFFERS   $1: $(cmp "$2" "$3" 2>&1 | head -n 1)"
    status=1
  fi
}
# Every CSV of either side's cases/ (a file only on one side is a difference too).
names="$( (cd "$base/cases" && ls -1 -- *.csv; cd "$out/cases" && ls -1 -- *.csv) 2> /dev/null | sort -u)"
[ -n "$names" ] || { echo "compare_results.sh: no case CSV on either side" >&2; exit 2; }
while IFS= read -r f; do verdict "cases/$f" "$base/cases/$f" "$out/cases/$f"; done <<< "$names"
for n in "${sweeps[@]}"; do verdict "sweeps/$n/points.csv" "$base/sweeps/$n/points.csv" "$out/sweeps/$n/points.csv"; done
if [ $status = 0 ]; then echo "compare_results.sh: every file is byte-identical to $base"; else echo "compare_results.sh: differences against $base"; fi
exit $status
