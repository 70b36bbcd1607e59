#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# An MPI rank lost before anything was written: rank 0 must not say that finished point-runs are
# kept in a journal (or a folder) that does not exist. Rank 1 of the job is this script itself
# (--lost-rank): it waits until rank 0, its sibling under mpirun, catches SIGTERM (the signal
# handler installed; rank 0 then waits in MPI_Init for a rank that never joins, so nothing is
# written), and kills itself with SIGKILL. Open MPI then stops rank 0 with SIGTERM.
#   test_sweep_mpi_rank_lost_early.sh <build>/apps/vpprox_sweep <source dir>
set -euo pipefail

if [ "${1:-}" = --lost-rank ]; then
  # Rank 1: find rank 0 (the other child of our parent), wait for its SIGTERM handler (bit 15 of
  # SigCgt in /proc/<pid>/status), then die as a crashed rank does.
  for _ in $(seq 1 1200); do
    for p in $(pgrep -P "$PPID"); do
      [ "$p" != $$ ] || continue
      mask=$(sed -n 's/^SigCgt:[[:space:]]*//p' "/proc/$p/status" 2> /dev/null || true)
      if [ -n "$mask" ] && (((16#$mask >> 14) & 1)); then kill -9 $$; fi
    done
    sleep 0.05
  done
  echo "lost rank: rank 0 never installed its SIGTERM handler" >&2
  exit 1
fi

exe="$1"
src="$2"
command -v mpirun > /dev/null || { echo "SKIP: mpirun not found (scripts/setup.sh installs openmpi-bin)"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mpi=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
fail() { echo "FAIL: $*"; cat "$tmp/log"; exit 1; }

out="$tmp/out"
rc=0
timeout 120 "${mpi[@]}" -np 1 "$exe" -c "$src/config/paper.yaml" -s "$src/config/sweeps/theta.yaml" -q -o "$out" --jobs 1 \
  : -np 1 "$0" --lost-rank > "$tmp/log" 2>&1 || rc=$?
[ "$rc" != 0 ] || fail "the job with a lost rank exited 0"
[ "$rc" != 124 ] || fail "the job with a lost rank did not stop within 120 s"
grep -q "lost rank:" "$tmp/log" && fail "the test's lost rank did not find rank 0"
[ ! -e "$out" ] || fail "rank 0 wrote $out although the sweep never started"
grep -q "kept in" "$tmp/log" && fail "rank 0 says finished point-runs are kept, none is"
grep -q "stopping on a signal before any point-run was kept (no $out/points.journal.csv)" "$tmp/log" ||
  fail "rank 0 did not say that nothing was kept"
echo "ok: a rank lost before any output (exit $rc): rank 0 says nothing was kept, and nothing is"
echo "1 passed, 0 failed"
