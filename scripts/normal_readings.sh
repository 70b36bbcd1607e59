#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The paper's 16 runs under each of the four readings of the normal error theta (issue 12):
# cases[*].normal_estimate = rotated_true | fixed_desired | fixed_in_base | fitted, everything
# else as config/paper.yaml. Writes <results>/normal_estimate/<reading>/ (CSVs + summary.csv).
#   scripts/normal_readings.sh [results]       # default: results/
# Called by scripts/reproduce.sh after the build; needs build/apps/vpprox_case.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$root/build}"
RESULTS="${1:-$root/results}"
ids=$(sed -n 's/^  - id: *\([0-9]*\).*/\1/p' "$root/config/paper.yaml")
for reading in rotated_true fixed_desired fixed_in_base fitted; do
  sets=()
  for id in $ids; do sets+=(--set "cases[id=$id].normal_estimate=$reading"); done
  "$BUILD_DIR/apps/vpprox_case" --all --quiet --config "$root/config/paper.yaml" \
    --output "$RESULTS/normal_estimate/$reading" "${sets[@]}"
  echo "normal_readings: $reading -> $RESULTS/normal_estimate/$reading/summary.csv"
done
