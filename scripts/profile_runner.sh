#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# Where the real runner's time goes outside Bullet (issue 7): samples BM_RunCase (case 1 of
# config/paper.yaml) with perf's DWARF call graphs, and attributes every sample inside runCase to
# Bullet's stepSimulation or to the function under runCase it is in (scripts/profile_breakdown.py).
# Optional tool: needs perf (Debian: apt-get install linux-perf) and the Release benchmark build
# of scripts/bench.sh (build-bench/).
#   scripts/profile_runner.sh
#   REPS=40 BUILD_DIR=... scripts/profile_runner.sh
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD_DIR="${BUILD_DIR:-$root/build-bench}"
bin="$BUILD_DIR/bench/vpprox_bench"
command -v perf > /dev/null || { echo "profile_runner: perf is not installed (apt-get install linux-perf)" >&2; exit 2; }
[ -x "$bin" ] || { echo "profile_runner: $bin is not built (run scripts/bench.sh first)" >&2; exit 2; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
perf record -q -F 2000 --call-graph dwarf,8192 -o "$tmp/perf.data" \
  "$bin" --benchmark_filter='BM_RunCase/case:1' --benchmark_repetitions="${REPS:-20}" > /dev/null 2>&1
perf script -i "$tmp/perf.data" 2> /dev/null | /usr/bin/python3 "$root/scripts/profile_breakdown.py"
