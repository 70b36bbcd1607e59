// SPDX-License-Identifier: GPL-2.0-or-later
// Shared helpers of the proximity tests: seeded random valid configurations, ray/plane readings,
// plane motion under a velocity of F_E (exponential map).
#pragma once

#include <cmath>
#include <functional>
#include <string>
#include <random>
#include <utility>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>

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

/*! A valid array whose three rays meet at P = (0, -0.2, 0): regular for most planes, but on the
    plane y = -0.2 (convergingPlane()) every hit is P and L_e has rank 1 (l = 0, eq. (21)). */
inline vpProximityArray convergingArray()
{
  const vpColVector P = vec3(0.0, -0.2, 0.0);
  std::vector<vpThinFieldSensor> s;
  for (const vpColVector &S : {vec3(-0.05, 0.0, 0.05), vec3(0.05, 0.0, 0.05), vec3(0.0, 0.0, -0.05)}) {
    vpColVector a = P - S;
    s.emplace_back(S, a.normalize());
  }
  return vpProximityArray(s);
}
inline vpPlane convergingPlane() { return vpPlane(0.0, 1.0, 0.0, 0.2); }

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

namespace vpprox_test
{
/*! Unit vector at angle \p tiltDeg from \p axis, toward the direction of azimuth \p phi about it. */
inline vpColVector tiltedFrom(const vpColVector &axis, double tiltDeg, double phi)
{
  vpColVector a = axis;
  a.normalize();
  vpColVector u = vpColVector::crossProd(a, std::fabs(a[0]) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0));
  u.normalize();
  const vpColVector w = vpColVector::crossProd(a, u);
  const double t = vpMath::rad(tiltDeg);
  vpColVector out = a * std::cos(t) + (u * std::cos(phi) + w * std::sin(phi)) * std::sin(t);
  return out.normalize();
}

/*! A flat plate in the x-z plane of F_E at y = -1 cm: sensors at the corners of a square of side
    \p side (m), numbered (-x,+z), (+x,+z), (-x,-z), (+x,-z) as the C of eq. (9) expects (rows:
    x difference, z difference, sum), axes -y tilted \p tiltDeg outward (diverging rays). */
inline std::vector<vpThinFieldSensor> plateSensors(double side = 0.08, double tiltDeg = 15.0)
{
  std::vector<vpThinFieldSensor> s;
  const double h = 0.5 * side;
  for (const auto &xz : {std::pair<double, double>{-h, h}, {h, h}, {-h, -h}, {h, -h}}) {
    const vpColVector S = vec3(xz.first, -0.01, xz.second);
    // tiltedFrom((0,-1,0), t, phi) leans toward (-sin phi, 0, cos phi): outward for phi = atan2(-x, z)
    s.emplace_back(S, tiltedFrom(vec3(0, -1, 0), tiltDeg, std::atan2(-xz.first, xz.second)));
  }
  return s;
}

/*! A plausible layout of a real prototype (the IROS 2022 one is not described in the paper; this is
    our guess at a 3D-printed mount): the four sensors of Table I's redundant array on their two
    rings, each axis pitched 10 deg out of the ring plane (away from the other ring) and every
    origin 5 mm further out, as a printed holder would place them. */
inline std::vector<vpThinFieldSensor> prototypeSensors()
{
  std::vector<vpThinFieldSensor> s;
  const double r = 0.075, d = 0.055, pitch = vpMath::rad(10.0);
  for (const auto &ad : {std::pair<double, double>{250.0, d}, {290.0, d}, {250.0, -d}, {290.0, -d}}) {
    const double a = vpMath::rad(ad.first), z = ad.second;
    const double sz = z > 0 ? 1.0 : -1.0;
    s.emplace_back(vec3(r * std::cos(a), r * std::sin(a), z),
                   vec3(std::cos(pitch) * std::cos(a), std::cos(pitch) * std::sin(a), sz * std::sin(pitch)));
  }
  return s;
}

/*! Random layout: N origins uniform in a 10 cm cube around F_E's origin, axes within 30 deg of -y. */
inline std::vector<vpThinFieldSensor> randomLayout(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> U(-0.05, 0.05), Ut(0.0, 30.0), Up(0.0, 2.0 * M_PI);
  std::vector<vpThinFieldSensor> s;
  for (unsigned int i = 0; i < n; ++i)
    s.emplace_back(vec3(U(rng), U(rng), U(rng)), tiltedFrom(vec3(0, -1, 0), Ut(rng), Up(rng)));
  return s;
}

/*! Perturbed sensors (an estimated model): origins moved up to \p dS (m) per coordinate, axes tilted
    up to \p dAxisDeg. */
inline std::vector<vpThinFieldSensor> perturbSensors(const std::vector<vpThinFieldSensor> &s, std::mt19937 &rng,
                                                     double dS = 0.005, double dAxisDeg = 5.0)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0), Ut(0.0, 1.0), Up(0.0, 2.0 * M_PI);
  std::vector<vpThinFieldSensor> out;
  for (const vpThinFieldSensor &x : s) {
    const vpColVector S = x.getOrigin() + vec3(dS * U(rng), dS * U(rng), dS * U(rng));
    out.emplace_back(S, tiltedFrom(x.getAxis(), dAxisDeg * Ut(rng), Up(rng)));
  }
  return out;
}
}  // namespace vpprox_test

namespace vpprox_test
{
/*! The code and message of the vpProximityException \p f throws (code -1: none thrown). */
struct Thrown {
  int code{-1};
  std::string message;
};
inline Thrown thrown(const std::function<void()> &f)
{
  try {
    f();
  } catch (const vpProximityException &e) {
    return {e.getCode(), e.getStringMessage()};
  }
  return {};
}
}  // namespace vpprox_test
