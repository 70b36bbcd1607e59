// Shared helpers of the proximity tests: seeded random valid configurations, ray/plane readings,
// plane motion under a velocity of F_E (exponential map).
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityArray.h>

#include "vpTestCompare.h"

namespace vpprox_test
{
inline vpColVector vec3(double x, double y, double z)
{
  vpColVector v(3);
  v[0] = x;
  v[1] = y;
  v[2] = z;
  return v;
}

/*! Random unit normal: (0,1,0) tilted by an angle uniform in [0, maxTiltDeg] about a random axis
    of the x-z plane (the paper's planes face the array, tilts up to ~40 deg keep every sensor facing). */
inline vpColVector randomNormal(std::mt19937 &rng, double maxTiltDeg = 40.0)
{
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const double tilt = vpMath::rad(maxTiltDeg) * U(rng);
  const double phi = 2.0 * M_PI * U(rng);
  // Rodrigues: (0,1,0) rotated by tilt about a = (cos phi, 0, sin phi): a x (0,1,0) = (-sin phi, 0, cos phi)
  return vec3(-std::sin(tilt) * std::sin(phi), std::cos(tilt), std::sin(tilt) * std::cos(phi));
}

/*! The plane seen from F_E' = F_E exp(v t): n' = R^T n, D' = D + n.t (plane {n.x + D = 0}). */
inline vpPlane movePlane(const vpPlane &ePlane, const vpColVector &v, double t)
{
  const vpHomogeneousMatrix eMe2 = vpExponentialMap::direct(v, t);
  const vpColVector n = vec3(ePlane.getA(), ePlane.getB(), ePlane.getC());
  const vpColVector n2 = eMe2.getRotationMatrix().t() * n;
  const vpColVector tr = vec3(eMe2[0][3], eMe2[1][3], eMe2[2][3]);
  return vpPlane(n2[0], n2[1], n2[2], ePlane.getD() + vpColVector::dotProd(n, tr));
}

/*! Random perturbation of the extrinsics: alpha +- maxDAlphaDeg, r and d scaled by 1 +- maxRel. */
inline std::vector<vpRingExtrinsics> perturb(const std::vector<vpRingExtrinsics> &x, std::mt19937 &rng,
                                             double maxDAlphaDeg = 10.0, double maxRel = 0.2)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  std::vector<vpRingExtrinsics> out = x;
  for (auto &e : out) {
    e.alpha += vpMath::rad(maxDAlphaDeg) * U(rng);
    e.r *= 1.0 + maxRel * U(rng);
    e.d *= 1.0 + maxRel * U(rng);
  }
  return out;
}

/*! A random 3xN matrix, rejected until well conditioned (smallest singular value > 0.1). */
inline vpMatrix randomC(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (;;) {
    vpMatrix C(3, n);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < n; ++j)
        C[i][j] = U(rng);
    vpColVector sv;
    vpMatrix Ct = C.t(), V;
    Ct.svd(sv, V);
    if (sv.getMinValue() > 0.1)
      return C;
  }
}

/*! One random valid configuration: a plane (normal near (0,1,0), distance 0.1-0.6 m) that every
    sensor of \p array sees, and the consistent readings. */
struct Config {
  vpPlane plane;
  vpColVector n;
  vpColVector delta;
};
inline Config randomConfig(const vpProximityArray &array, std::mt19937 &rng, double maxTiltDeg = 40.0)
{
  std::uniform_real_distribution<double> Ud(0.1, 0.6);
  for (;;) {
    Config c;
    c.n = randomNormal(rng, maxTiltDeg);
    c.plane = vpPlane(c.n[0], c.n[1], c.n[2], Ud(rng));
    try {
      c.delta = array.measure(c.plane);
    } catch (...) {
      continue;
    }
    bool facing = true;
    for (unsigned int i = 0; i < array.size(); ++i)
      facing = facing && vpColVector::dotProd(c.n, array.getSensor(i).getAxis()) < -0.05;
    if (facing)
      return c;
  }
}

/*! An array of N sensors with random alphas in [240, 300] deg, alternating rings d = +-5.5 cm,
    r = 7 cm, combination C (identity when N = 3 and C empty). */
inline std::vector<vpRingExtrinsics> randomExtrinsics(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> Ua(240.0, 300.0);
  std::vector<vpRingExtrinsics> x(n);
  for (unsigned int i = 0; i < n; ++i)
    x[i] = {0.07, (i % 2 == 0) ? 0.055 : -0.055, vpMath::rad(Ua(rng))};
  return x;
}

/*! Read-only (i,j) view of a ViSP matrix or vector, for nearMatrix of vpTestCompare.h. */
struct VpView {
  const vpArray2D<double> &m;
  double operator()(unsigned int i, unsigned int j) const { return m[i][j]; }
};
/*! nearMatrix for ViSP types (vpMatrix, vpColVector, ...). */
inline ::testing::AssertionResult nearVp(const vpArray2D<double> &a, const vpArray2D<double> &b, unsigned int rows,
                                         unsigned int cols, double rel_tol, double abs_tol = 0.0)
{
  if (a.getRows() != rows || b.getRows() != rows || a.getCols() != cols || b.getCols() != cols)
    return ::testing::AssertionFailure() << "sizes " << a.getRows() << "x" << a.getCols() << " and " << b.getRows()
                                         << "x" << b.getCols() << ", expected " << rows << "x" << cols;
  return nearMatrix(VpView{a}, VpView{b}, rows, cols, rel_tol, abs_tol);
}

inline double maxAbs(const vpMatrix &M)
{
  double m = 0.0;
  for (unsigned int i = 0; i < M.getRows(); ++i)
    for (unsigned int j = 0; j < M.getCols(); ++j)
      m = std::max(m, std::fabs(M[i][j]));
  return m;
}
}  // namespace vpprox_test
