// SPDX-License-Identifier: GPL-2.0-or-later
// Internal (not installed): turns a kernel Status into a vpProximityException with a clear message.
#pragma once

#include "vpProximityKernel.h"

namespace vpproxdetail
{
/*! Throws the vpProximityException matching \p st (does nothing for Status::Ok). The message names
    \p where, the quantity at fault (sensor index, n_T, reading, l) with its value and allowed range.
    \p delta (g.n readings) may be null. Slow path only: called after a kernel returned an error. */
void throwIfError(vpProximityKernel::Status st, const char *where, const vpProximityKernel::Geometry &g,
                  const vpProximityKernel::Vec3 &n_T, int bad_sensor, const double *delta,
                  double l = 0.0, double l_scale = 0.0);
}  // namespace vpproxdetail
