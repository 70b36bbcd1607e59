// SPDX-License-Identifier: GPL-2.0-or-later
// The servo library alone, from an installed prefix: one step of the new law on the paper's
// minimal array, checked against e_dot = -lambda e (L_e v = -lambda e), and the installed version.h.
#include <cmath>
#include <cstring>
#include <iostream>

#include <visp_proximity/version.h>
#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

static_assert(VPPROX_VERSION_NUM == 10000 * VPPROX_VERSION_MAJOR + 100 * VPPROX_VERSION_MINOR + VPPROX_VERSION_PATCH,
              "version.h: VPPROX_VERSION_NUM");

int main(int argc, char **argv)
{
  const vpProximityArray array = vpProximityArray::paperMinimal();
  vpServoProximity task(array);
  task.setLambda(0.5);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);
  task.setDesiredDistance(0.20);
  const double t = 12.0 * M_PI / 180.0;  // plane 35 cm away, tilted 12 deg about z of F_E
  const vpPlane ePlane(-std::sin(t), std::cos(t), 0.0, 0.35);
  vpColVector n_T(3);
  n_T[0] = ePlane.getA(); n_T[1] = ePlane.getB(); n_T[2] = ePlane.getC();
  vpColVector v(6);
  task.computeControlLaw(array.measure(ePlane), n_T, v);
  const vpColVector edot = task.getInteractionMatrix() * v, e = task.getError();
  double err = 0.0;
  for (unsigned i = 0; i < 3; ++i) err = std::max(err, std::fabs(edot[i] + 0.5 * e[i]));
  std::cout << "visp_proximity " << VPPROX_VERSION_STRING << ": v = " << v.t() << ", |L v + lambda e| = " << err
            << "\n";
  if (argc > 1 && std::strcmp(argv[1], VPPROX_VERSION_STRING) != 0) {
    std::cout << "version.h says " << VPPROX_VERSION_STRING << ", the project " << argv[1] << "\n";
    return 1;
  }
  if (!(err < 1e-9) || !(e.frobeniusNorm() > 1e-3)) return 1;
  std::cout << "consumer_proximity: ok" << std::endl;
  return 0;
}
