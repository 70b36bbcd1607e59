#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# One command: install dependencies, build, run the paper's 16 case-study runs (4 cases x
# {minimal, redundant} x {classical, new}), the same 16 under the four readings of the normal error
# (scripts/normal_readings.sh), plot them and write results/REPORT.md.
#   scripts/reproduce.sh                  # everything, results in results/
#   RESULTS=out scripts/reproduce.sh      # another output folder
#   RENDER=0 scripts/reproduce.sh         # no scene snapshots
#   VIDEO=25 scripts/reproduce.sh         # also an AVI video per run at 25 fps (results/videos/)
#   SWEEPS=0 scripts/reproduce.sh         # without the sweeps of config/sweeps/ (results/sweeps/)
#   DOMAINS=0 scripts/reproduce.sh        # without the convergence domains of config/domains/ (results/domains/)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
BUILD_DIR="${BUILD_DIR:-$root/build}"
RESULTS="${RESULTS:-$root/results}"
RENDER="${RENDER:-1}"
cmake -S "$root" -B "$BUILD_DIR" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD_DIR" -j "$(nproc)" --target vpprox_case vpprox_stability_map
render_opt=()
[ "$RENDER" = "1" ] && render_opt=(--render)
[ -n "${VIDEO:-}" ] && render_opt+=(--video "$VIDEO")
"$BUILD_DIR/apps/vpprox_case" --all --config "$root/config/paper.yaml" --output "$RESULTS" "${render_opt[@]}"
BUILD_DIR="$BUILD_DIR" "$root/scripts/normal_readings.sh" "$RESULTS"
BUILD_DIR="$BUILD_DIR" "$root/scripts/joint_space.sh" "$RESULTS"
"$BUILD_DIR/apps/vpprox_stability_map" --config "$root/config/paper.yaml" --output "$RESULTS" | tee "$RESULTS/stability_map.txt"
if [ "${SWEEPS:-1}" = 1 ]; then  # the convergence-domain sweeps of config/sweeps/ (about 2 min on 2 cores)
  BUILD_DIR="$BUILD_DIR" RESULTS="$RESULTS/sweeps" "$root/scripts/sweeps.sh"
fi
if [ "${DOMAINS:-1}" = 1 ]; then  # certified and sampled convergence domains, error budgets (about 10 min on 2 cores)
  cmake --build "$BUILD_DIR" -j "$(nproc)" --target vpprox_domain
  for d in case4 case2 budget; do
    "$BUILD_DIR/apps/vpprox_domain" -c "$root/config/paper.yaml" -s "$root/config/domains/$d.yaml" -o "$RESULTS/domains/$d" -q
    /usr/bin/python3 "$root/scripts/plot_domain.py" "$RESULTS/domains/$d"
  done
fi
/usr/bin/python3 "$root/scripts/plot_results.py" "$RESULTS"
/usr/bin/python3 "$root/scripts/make_report.py" "$RESULTS"
echo "reproduce: see $RESULTS/REPORT.md"
