// SPDX-License-Identifier: GPL-2.0-or-later
// MPI mode of vpprox_sweep (issue 18): the same sweep distributed over the ranks of an Open MPI
// job. Rank 0 owns the output folder (vpSweepSession: lock, journal, points.csv, summary.md) and
// hands out the pending point-runs in chunks as ranks ask for them, so that a slow point never
// holds a rank idle; every rank (rank 0 included) runs its chunks on its own --jobs threads.
#pragma once

#include <atomic>
#include <string>

#include <casestudy/vpSweep.h>

/*! True when this process was started by mpirun / mpiexec (Open MPI's or a PMI launcher's
    environment), whether or not this build has MPI. */
bool vpSweepLaunchedByMpi();
/*! True when this build has the MPI mode (CMake found MPI). */
bool vpSweepHasMpi();

/*! Runs the sweep as one rank of the MPI job (call only when vpSweepLaunchedByMpi() and
    vpSweepHasMpi()). Returns the process exit code (0 done, 2 refused, 3 write error, 130
    interrupted); every rank returns the same code. */
int vpSweepRunMpi(const vpSweepPlan &plan, const vpSweepOptions &opt);
