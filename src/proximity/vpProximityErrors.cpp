// SPDX-License-Identifier: GPL-2.0-or-later
#include "vpProximityErrors.h"

#include <cmath>
#include <sstream>

#include <visp_proximity/vpProximityException.h>

namespace vpproxdetail
{
void throwIfError(vpProximityKernel::Status st, const char *where, const vpProximityKernel::Geometry &g,
                  const vpProximityKernel::Vec3 &n_T, int bad, const double *delta, double l, double l_scale)
{
  using vpProximityKernel::Status;
  if (st == Status::Ok)
    return;
  std::ostringstream os;
  os.precision(10);
  os << where << ": ";
  int code = vpProximityException::badParameter;
  switch (st) {
  case Status::Ok:
    return;
  case Status::BadSize:
    code = vpProximityException::badDimension;
    os << "readings must have N = " << g.n << " entries";
    break;
  case Status::InvalidNormal:
    code = vpProximityException::invalidNormal;
    os << "normal n_T = (" << n_T(0) << ", " << n_T(1) << ", " << n_T(2) << ") has norm " << n_T.norm()
       << ", must be finite and unit within " << vpProximityKernel::kNormalUnitTolerance;
    break;
  case Status::SensorNotFacing: {
    code = vpProximityException::sensorNotFacing;
    const double c = (bad >= 0 && bad < g.n) ? n_T.dot(g.axes.col(bad)) : std::nan("");
    os << "sensor " << bad + 1 << " (numbered from 1): n_T . n_S = " << c << ", must be < -" << vpProximityKernel::kMinFacing
       << " (sensor axis parallel to or facing away from the plane)";
    break;
  }
  case Status::Singular:
    if (!std::isfinite(l) || !std::isfinite(l_scale)) {  // |l| >= eps fails for a NaN too: not a small l
      code = vpProximityException::nonFinite;
      os << "l (eq. 21) = " << l << " (l_scale = " << l_scale << ") is not finite: overflow of the readings";
      break;
    }
    code = vpProximityException::degenerateGeometry;
    os << "interaction matrix singular: l (eq. 21) = " << l << ", |l| must be >= "
       << vpProximityKernel::kMinRelativeL << " * l_scale = " << vpProximityKernel::kMinRelativeL * l_scale;
    break;
  case Status::NonFinite:
    code = vpProximityException::noIntersection;
    os << "reading delta[" << bad << "] = " << ((delta && bad >= 0) ? delta[bad] : std::nan(""))
       << " is not finite (sensor ray without intersection?)";
    break;
  }
  throw vpProximityException(code, os.str());
}
}  // namespace vpproxdetail
