#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The shipped sweeps of config/sweeps/ (issue 13): each run by vpprox_sweep (Release build in
# build/), results in results/sweeps/<name>/ (points.csv, summary.md), then their maps
# (scripts/plot_sweep.py, PNG + PDF in results/sweeps/<name>/figures/).
#   scripts/sweeps.sh                       # every sweep: the dense kinematic maps and the coarser Bullet ones
#   scripts/sweeps.sh theta scale           # some of them (names of config/sweeps/*.yaml)
#   PLANT=kinematic scripts/sweeps.sh       # only the kinematic sweeps (PLANT=bullet: only the Bullet ones)
#   JOBS=2 RESULTS=out BUILD_DIR=build scripts/sweeps.sh
# A sweep interrupted (Ctrl-C, kill) resumes where it stopped when the script is run again; a
# finished one is run again from the start (its folder is rewritten, with the same bytes).
# Kinematic sweeps: theta, extrinsics_vs_theta, scale, initial_pose. Bullet: the same names with
# _bullet (coarser grids). See each file's comment for its size.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$root/build}"
RESULTS="${RESULTS:-$root/results/sweeps}"
JOBS="${JOBS:-$(nproc)}"
PLANT="${PLANT:-all}"
case "$PLANT" in all | kinematic | bullet) ;; *) echo "sweeps.sh: PLANT=$PLANT; allowed: all, kinematic, bullet" >&2; exit 2 ;; esac

names=("$@")
if [ ${#names[@]} -eq 0 ]; then
  for f in "$root"/config/sweeps/*.yaml; do names+=("$(basename "$f" .yaml)"); done
fi
for n in "${names[@]}"; do
  [ -f "$root/config/sweeps/$n.yaml" ] || { echo "sweeps.sh: no sweep config/sweeps/$n.yaml" >&2; exit 2; }
done

cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release > /dev/null
cmake --build "$BUILD_DIR" -j "$(nproc)" --target vpprox_sweep

done_dirs=()
for n in "${names[@]}"; do
  file="$root/config/sweeps/$n.yaml"
  plant="$(sed -n 's/^ *plant: *\([a-z]*\).*/\1/p' "$file" | head -n 1)"
  if [ "$PLANT" != all ] && [ "$plant" != "$PLANT" ]; then continue; fi
  echo "sweeps.sh: $n ($plant plant)"
  start=$(date +%s)
  "$BUILD_DIR/apps/vpprox_sweep" -c "$root/config/paper.yaml" -s "$file" -o "$RESULTS/$n" --jobs "$JOBS"
  echo "sweeps.sh: $n done in $(($(date +%s) - start)) s: $RESULTS/$n/summary.md"
  done_dirs+=("$RESULTS/$n")
done
if [ ${#done_dirs[@]} -gt 0 ]; then
  /usr/bin/python3 "$root/scripts/plot_sweep.py" "${done_dirs[@]}"
fi
