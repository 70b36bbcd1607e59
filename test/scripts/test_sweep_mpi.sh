#!/usr/bin/env bash
# SPDX-License-Identifier: GPL-2.0-or-later
# vpprox_sweep beyond one machine (issue 18): the MPI mode and the shards give the same points.csv
# and summary.md bytes as --jobs 1; a rank killed mid-sweep stops the job with a message naming
# the journal, keeps every finished point-run, and a rerun (without MPI) resumes to the same bytes.
#   test_sweep_mpi.sh <build>/apps/vpprox_sweep <source dir>
set -euo pipefail
exe="$1"
src="$2"
command -v mpirun > /dev/null || { echo "SKIP: mpirun not found (scripts/setup.sh installs openmpi-bin)"; exit 77; }
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
mpi=(mpirun --oversubscribe)
[ "$(id -u)" = 0 ] && mpi+=(--allow-run-as-root)
sweep=(-c "$src/config/paper.yaml" -s "$src/config/sweeps/theta.yaml" -q)
fail() { echo "FAIL: $*"; exit 1; }

# 1. The reference: one machine, one thread (2 s runs: 484 point-runs in about a second).
"$exe" "${sweep[@]}" --set control.duration_s=2 -o "$tmp/j1" --jobs 1
"$exe" "${sweep[@]}" --set control.duration_s=2 -o "$tmp/j2" --jobs 2
cmp "$tmp/j1/points.csv" "$tmp/j2/points.csv" || fail "--jobs 2 differs from --jobs 1"
for np in 1 2 3; do
  "${mpi[@]}" -np "$np" "$exe" "${sweep[@]}" --set control.duration_s=2 -o "$tmp/np$np" --jobs 1 ||
    fail "mpirun -np $np exited with $?"
  cmp "$tmp/j1/points.csv" "$tmp/np$np/points.csv" || fail "mpirun -np $np: points.csv differs from --jobs 1"
  cmp "$tmp/j1/summary.md" "$tmp/np$np/summary.md" || fail "mpirun -np $np: summary.md differs from --jobs 1"
  [ ! -e "$tmp/np$np/points.journal.csv" ] || fail "mpirun -np $np left its journal"
  echo "ok: mpirun -np $np == --jobs 1 ($(($(wc -l < "$tmp/j1/points.csv") - 1)) point-runs)"
done

# 2. Three shards, merged: the same bytes.
for k in 1 2 3; do "$exe" "${sweep[@]}" --set control.duration_s=2 -o "$tmp/sh" --shard "$k/3" --jobs 1; done
"$exe" merge "$tmp/sh" 2> "$tmp/merge.err" || { cat "$tmp/merge.err"; fail "merge exited with $?"; }
cmp "$tmp/j1/points.csv" "$tmp/sh/points.csv" || fail "merged shards: points.csv differs"
cmp "$tmp/j1/summary.md" "$tmp/sh/summary.md" || fail "merged shards: summary.md differs"
rm -rf "$tmp/sh/shard-2-of-3"
if "$exe" merge "$tmp/sh" 2> "$tmp/merge.err"; then fail "merge accepted a missing shard"; fi
grep -q "shard 2/3 is missing" "$tmp/merge.err" || { cat "$tmp/merge.err"; fail "merge: no message for the missing shard"; }
echo "ok: 3 shards merged == --jobs 1; a missing shard is refused"

# 3. A rank killed mid-sweep (10 s runs: several seconds in all).
"$exe" "${sweep[@]}" -o "$tmp/full" --jobs 2
out="$tmp/killed"
( set +e; "${mpi[@]}" -np 3 "$exe" "${sweep[@]}" -o "$out" --jobs 1 > "$tmp/killed.log" 2>&1; echo $? > "$tmp/killed.rc" ) &
job=$!
n=0
for _ in $(seq 1 600); do
  n=$( (wc -l < "$out/points.journal.csv") 2> /dev/null || echo 0)
  [ "$n" -gt 12 ] && break
  sleep 0.05
done
[ "$n" -gt 12 ] || fail "the MPI sweep wrote no journal"
victim=""
for p in $(pgrep -f "$exe"); do
  if tr '\0' '\n' < "/proc/$p/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=1"; then victim=$p; fi
done
[ -n "$victim" ] || fail "no process of rank 1 found"
kill -9 "$victim"
wait "$job" || true
rc=$(cat "$tmp/killed.rc")
[ "$rc" != 0 ] || fail "the job with a killed rank exited 0"
grep -q "rank 1" "$tmp/killed.log" || { cat "$tmp/killed.log"; fail "no message names the lost rank"; }
grep -q "kept in $out/points.journal.csv" "$tmp/killed.log" || { cat "$tmp/killed.log"; fail "no message names the journal"; }
kept=$(($(wc -l < "$out/points.journal.csv") - 2))
[ "$kept" -gt 0 ] || fail "no finished point-run was kept"
[ ! -e "$out/points.csv" ] || fail "a points.csv appeared although the sweep did not finish"
"$exe" "${sweep[@]}" -o "$out" --jobs 2 || fail "the resume exited with $?"
cmp "$tmp/full/points.csv" "$out/points.csv" || fail "resumed sweep differs from an uninterrupted one"
cmp "$tmp/full/summary.md" "$out/summary.md" || fail "resumed summary differs from an uninterrupted one"
echo "ok: rank 1 killed (exit $rc, $kept point-runs kept), resumed without MPI == uninterrupted"
echo "1 passed, 0 failed"
