#!/bin/bash
# SPDX-License-Identifier: GPL-2.0-or-later
# A sweep of vpprox_sweep on a SLURM cluster, two ways (issue 18). Submit from the repository's
# root, after a Release build in build/ on a shared file system:
#
#   1. One MPI job (rank 0 writes the output folder; points handed out as ranks finish theirs):
#        sbatch --ntasks=64 --cpus-per-task=2 scripts/slurm/sweep.sbatch mpi config/sweeps/initial_pose_bullet.yaml out
#   2. A job array of independent shards, then a merge (no MPI needed):
#        sbatch --array=1-64 --cpus-per-task=2 scripts/slurm/sweep.sbatch shard config/sweeps/initial_pose_bullet.yaml out
#        sbatch --dependency=afterok:<array job id> scripts/slurm/sweep.sbatch merge - out
#
# Both give the points.csv bytes of one run on one machine. An interrupted job (time limit, node
# failure) is resumed by submitting the same command again: the finished point-runs are kept.
#SBATCH --job-name=vpprox_sweep
#SBATCH --time=02:00:00
#SBATCH --output=vpprox_sweep-%A_%a.log
set -euo pipefail
mode="$1"
sweep="$2"
out="$3"
exe="${VPPROX_SWEEP:-build/apps/vpprox_sweep}"
jobs="${SLURM_CPUS_PER_TASK:-1}"
case "$mode" in
  mpi)
    srun --mpi=pmix "$exe" -c config/paper.yaml -s "$sweep" -o "$out" --jobs "$jobs" --quiet ;;
  shard)
    n="${SLURM_ARRAY_TASK_COUNT:?submit with --array=1-N}"
    "$exe" -c config/paper.yaml -s "$sweep" -o "$out" --jobs "$jobs" --quiet --shard "${SLURM_ARRAY_TASK_ID}/$n" ;;
  merge)
    "$exe" merge "$out" ;;
  *)
    echo "sweep.sbatch: mode '$mode'; allowed: mpi, shard, merge" >&2
    exit 2 ;;
esac
