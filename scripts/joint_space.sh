#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# The paper's 16 runs under three choices the paper leaves open (issue 16), everything else as
# config/paper.yaml:
#   joint_velocities   the law outputs joint velocities from the robot Jacobian (control.command)
#   joint_limits       the same plus joint-limit avoidance in the null space of the task
#                      (control.secondary_task)
#   ik_max_margin      the initial joint configuration chosen by robot.ik_seed: max_margin
# Writes <results>/variants/<name>/ (CSVs + summary.csv).
#   scripts/joint_space.sh [results]       # default: results/
# Called by scripts/reproduce.sh after the build; needs build/apps/vpprox_case.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$root/build}"
RESULTS="${1:-$root/results}"
run() {
  local name="$1"; shift
  "$BUILD_DIR/apps/vpprox_case" --all --quiet --config "$root/config/paper.yaml" \
    --output "$RESULTS/variants/$name" "$@"
  echo "joint_space: $name -> $RESULTS/variants/$name/summary.csv"
}
run joint_velocities --set control.command=joint_velocities
run joint_limits --set control.command=joint_velocities --set control.secondary_task=joint_limits
run ik_max_margin --set robot.ik_seed=max_margin
