// SPDX-License-Identifier: GPL-2.0-or-later
// Proximity array, Thomas & Chaumette RA-L 2023, Fig. 2, eq. (6)-(11), Table I; any sensor layout.
#include <visp_proximity/vpProximityArray.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include <Eigen/SVD>

#include <visp3/core/vpMath.h>

#include <visp_proximity/vpProximityException.h>
#include "vpProximityKernel.h"

#include "vpProximityErrors.h"

namespace
{
void checkC(const vpMatrix &C, unsigned int n)
{
  if (C.getRows() != 3 || C.getCols() != n) {
    std::ostringstream os;
    os << "vpProximityArray: C must be 3x" << n << " (3 x number of sensors), got " << C.getRows() << "x"
       << C.getCols();
    throw vpProximityException(vpProximityException::badCombination, os.str());
  }
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < n; ++j)
      if (!std::isfinite(C[i][j])) {
        std::ostringstream os;
        os << "vpProximityArray: C(" << i << "," << j << ") = " << C[i][j] << " is not finite";
        throw vpProximityException(vpProximityException::badCombination, os.str());
      }
  // Full rank: smallest singular value relative to the largest.
  vpProximityKernel::Mat3N Ck(3, n);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < n; ++j)
      Ck(i, j) = C[i][j];
  // Construction only (not the control loop): an SVD is fine here.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(Eigen::MatrixXd(Ck), Eigen::ComputeThinU);
  const double smax = svd.singularValues()(0);
  const double smin = svd.singularValues()(2);
  if (!(smax > 0.0) || !(smin > 1e-9 * smax)) {
    std::ostringstream os;
    os << "vpProximityArray: C must have rank 3; singular values min " << smin << ", max " << smax
       << " (ratio must exceed 1e-9)";
    throw vpProximityException(vpProximityException::badCombination, os.str());
  }
}

vpMatrix identity3(std::size_t n)
{
  if (n != 3) {
    std::ostringstream os;
    os << "vpProximityArray: the minimal array (C = I3) needs exactly 3 sensors, got " << n
       << "; give a 3xN combination matrix C for N != 3";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  vpMatrix I(3, 3, 0.0);
  I[0][0] = I[1][1] = I[2][2] = 1.0;
  return I;
}

void checkNormal(const vpColVector &n, const char *where)
{
  if (n.size() != 3) {
    std::ostringstream os;
    os << where << ": normal n_T must be a 3-vector, got size " << n.size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
}
}  // namespace

namespace
{
// Gilbert's algorithm for the point p of conv{a_i} nearest the origin (the axes a_i are unit):
// x <- the point of the segment [x, a_k] nearest 0, a_k minimising x . a_k. Every iterate lies in
// the hull, so |x| >= dist(0, hull) = the best facing margin; and n = -x/|x| faces every axis with
// margin min_i (x . a_i) / |x|, a lower bound of it. The loop stops when the two bounds meet
// (relative gap 1e-12), when |x| <= kMinFacing (no plane can be faced with the kernel's margin),
// or after a fixed number of steps (the certified lower bound is then returned).
void facingPlane(const vpProximity::Mat3N &axes, vpProximity::Vec3 &n, double &margin)
{
  using vpProximity::Vec3;
  const int N = static_cast<int>(axes.cols());
  Vec3 x = axes.col(0);
  margin = -1.0;
  n = Vec3::Zero();
  for (int it = 0; it < 100000; ++it) {
    int k = 0;
    double m = x.dot(axes.col(0));
    for (int i = 1; i < N; ++i) {
      const double d = x.dot(axes.col(i));
      if (d < m) {
        m = d;
        k = i;
      }
    }
    const double x2 = x.squaredNorm(), xn = std::sqrt(x2);
    if (xn <= vpProximity::kMinFacing)
      break;
    if (m / xn > margin) {
      margin = m / xn;
      n = -x / xn;
    }
    if (x2 - m <= 1e-12 * x2)
      break;
    const Vec3 d = axes.col(k) - x;
    const double dd = d.squaredNorm();
    if (!(dd > 0.0))
      break;
    const double t = std::min(1.0, std::max(0.0, -x.dot(d) / dd));
    x += t * d;
  }
}

void throwAt(int code, const std::string &msg) { throw vpProximityException(code, "vpProximityArray: " + msg); }
}  // namespace

struct vpProximityArray::Builder {
  // Validates the sensors and C, fills the geometry, the facing plane, and tests the rank of L_e.
  static void finish(Data &d)
  {
    const std::size_t n = d.sensors.size();
    checkC(d.C, static_cast<unsigned int>(n));
    vpProximity::Geometry &g = d.geometry;
    g.C.resize(3, static_cast<Eigen::Index>(n));
    for (std::size_t j = 0; j < n; ++j)
      for (unsigned int i = 0; i < 3; ++i)
        g.C(i, static_cast<Eigen::Index>(j)) = d.C[i][static_cast<unsigned int>(j)];
    g.identityC = n == 3 && g.C.isIdentity(0.0);  // exactly I_3: eq. (8), see Geometry

    vpProximity::Vec3 nStar;
    facingPlane(g.axes, nStar, d.facingMargin);
    if (!(d.facingMargin > vpProximity::kMinFacing)) {
      std::ostringstream os;
      os.precision(10);
      os << "the " << n << " sensor axes cannot all face one plane: the best margin max_n min_i (-n . n_Si) is "
         << std::max(d.facingMargin, 0.0) << ", must exceed " << vpProximity::kMinFacing
         << " (the origin lies in, or within that distance of, the convex hull of the axes)";
      throwAt(vpProximityException::noFacingPlane, os.str());
    }
    for (unsigned int k = 0; k < 3; ++k)
      d.facingNormal[k] = nStar(static_cast<Eigen::Index>(k));

    // Rank 3 of L_e: eq. (21) at the plane facing n*, in front of every sensor at a distance of
    // the array's own size (the test is scale-free), then at planes tilted 15 deg from it.
    double extent = 0.0;
    for (std::size_t j = 0; j < n; ++j)
      extent = std::max(extent, g.origins.col(static_cast<Eigen::Index>(j)).norm());
    if (!(extent > 0.0))
      extent = 1.0;
    vpProximity::Vec3 u = nStar.unitOrthogonal(), w = nStar.cross(u);
    const double c15 = std::cos(vpMath::rad(15.0)), s15 = std::sin(vpMath::rad(15.0));
    const vpProximity::Vec3 probes[5] = {nStar, c15 * nStar + s15 * u, c15 * nStar - s15 * u, c15 * nStar + s15 * w,
                                         c15 * nStar - s15 * w};
    bool regular = false;
    double lastL = 0.0, lastScale = 0.0;
    for (const vpProximity::Vec3 &pn : probes) {
      double D = -1e300;
      bool facing = true;
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Index jj = static_cast<Eigen::Index>(j);
        D = std::max(D, -pn.dot(g.origins.col(jj)));
        facing = facing && pn.dot(g.axes.col(jj)) < -vpProximity::kMinFacing;
      }
      if (!facing)
        continue;
      D += extent;
      vpProximity::VecN delta(static_cast<Eigen::Index>(n));
      for (std::size_t j = 0; j < n; ++j) {
        const Eigen::Index jj = static_cast<Eigen::Index>(j);
        delta(jj) = -(pn.dot(g.origins.col(jj)) + D) / pn.dot(g.axes.col(jj));  // ray / plane
      }
      vpProximity::Reduced r;
      if (vpProximityKernel::reduce(g, delta, pn, r) != vpProximityKernel::Status::Ok)
        continue;
      lastL = vpProximityKernel::lValue(r, &lastScale);
      if (vpProximityKernel::lIsRegular(lastL, lastScale)) {
        regular = true;
        break;
      }
    }
    if (!regular) {
      std::ostringstream os;
      os << "L_e has rank < 3 at the plane facing every sensor and at four planes tilted 15 deg from it (l = "
         << lastL << ", |l| must be >= " << vpProximity::kMinRelativeL << " * l_scale = "
         << vpProximity::kMinRelativeL * lastScale
         << "): the sensor rays lie in one plane (collinear hits), or C combines them into fewer than 3 "
            "independent features";
      throwAt(vpProximityException::degenerateGeometry, os.str());
    }
  }
};

namespace
{
void checkCount(std::size_t n)
{
  if (n < 3 || n > static_cast<std::size_t>(vpProximity::kMaxSensors)) {
    std::ostringstream os;
    os << "number of sensors N = " << n << ", must be in [3, " << vpProximity::kMaxSensors << "]";
    throwAt(vpProximityException::badDimension, os.str());
  }
}
}  // namespace

vpProximityArray::vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics, const vpMatrix &C)
{
  const std::size_t n = extrinsics.size();
  checkCount(n);
  for (std::size_t i = 0; i < n; ++i) {
    const vpRingExtrinsics &x = extrinsics[i];
    if (!std::isfinite(x.r) || !std::isfinite(x.d) || !std::isfinite(x.alpha) || x.r < 0.0) {
      std::ostringstream os;
      os << "sensor " << i + 1 << " (numbered from 1) extrinsics (r, d, alpha) = (" << x.r << ", " << x.d << ", "
         << x.alpha << "), must be finite with r >= 0 (m, m, rad)";
      throwAt(vpProximityException::badParameter, os.str());
    }
  }
  auto d = std::make_shared<Data>();
  d->ring = true;
  d->rings = extrinsics;
  d->C = C;
  vpProximity::Geometry &g = d->geometry;
  g.n = static_cast<int>(n);
  g.origins.resize(3, static_cast<Eigen::Index>(n));
  g.axes.resize(3, static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const vpRingExtrinsics &x = extrinsics[j];
    const double ca = std::cos(x.alpha), sa = std::sin(x.alpha);
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    g.origins.col(jj) << x.r * ca, x.r * sa, x.d;  // eq. (8)
    g.axes.col(jj) << ca, sa, 0.0;
    d->sensors.push_back(vpThinFieldSensor::fromRing(x.r, x.d, x.alpha));
  }
  Builder::finish(*d);
  m_data = std::move(d);
}

vpProximityArray::vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics)
    : vpProximityArray(extrinsics, identity3(extrinsics.size()))
{
}

vpProximityArray::vpProximityArray(const std::vector<vpThinFieldSensor> &sensors, const vpMatrix &C)
{
  const std::size_t n = sensors.size();
  checkCount(n);
  auto d = std::make_shared<Data>();
  d->sensors = sensors;
  d->C = C;
  vpProximity::Geometry &g = d->geometry;
  g.n = static_cast<int>(n);
  g.origins.resize(3, static_cast<Eigen::Index>(n));
  g.axes.resize(3, static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const vpColVector &S = sensors[j].getOrigin(), &a = sensors[j].getAxis();
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    g.origins.col(jj) << S[0], S[1], S[2];
    g.axes.col(jj) << a[0], a[1], a[2];
    if (!g.origins.col(jj).allFinite()) {
      std::ostringstream os;
      os << "sensor " << j + 1 << " (numbered from 1): origin S = (" << S[0] << ", " << S[1] << ", " << S[2]
         << ") is not finite";
      throwAt(vpProximityException::badParameter, os.str());
    }
    const double norm = g.axes.col(jj).norm();
    if (!(std::fabs(norm - 1.0) <= vpProximity::kAxisUnitTolerance)) {
      std::ostringstream os;
      os.precision(17);
      os << "sensor " << j + 1 << " (numbered from 1): axis n_S = (" << a[0] << ", " << a[1] << ", " << a[2]
         << ") has norm " << norm << ", must be unit within " << vpProximity::kAxisUnitTolerance;
      throwAt(vpProximityException::axisNotUnit, os.str());
    }
  }
  Builder::finish(*d);
  m_data = std::move(d);
}

vpProximityArray::vpProximityArray(const std::vector<vpThinFieldSensor> &sensors)
    : vpProximityArray(sensors, identity3(sensors.size()))
{
}

vpMatrix vpProximityArray::redundantC()
{
  // eq. (9)
  vpMatrix C(3, 4);
  const double v[3][4] = {{1, -1, 1, -1}, {1, 1, -1, -1}, {1, 1, 1, 1}};
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 4; ++j)
      C[i][j] = v[i][j];
  return C;
}

vpProximityArray vpProximityArray::paperMinimal()
{
  // Table I: r = 7 cm, ring 1 at d = 5.5 cm, ring 2 at d = -5.5 cm.
  const double r = 0.07, d = 0.055;
  return vpProximityArray({{r, d, vpMath::rad(250)}, {r, d, vpMath::rad(290)}, {r, -d, vpMath::rad(270)}});
}

vpProximityArray vpProximityArray::paperRedundant()
{
  const double r = 0.07, d = 0.055;
  return vpProximityArray({{r, d, vpMath::rad(250)},
                           {r, d, vpMath::rad(290)},
                           {r, -d, vpMath::rad(250)},
                           {r, -d, vpMath::rad(290)}},
                          redundantC());
}

const vpThinFieldSensor &vpProximityArray::getSensor(unsigned int i) const
{
  if (i >= size()) {
    std::ostringstream os;
    os << "vpProximityArray::getSensor: index " << i << " out of range [0, " << size() << ")";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  return m_data->sensors[i];
}

const std::vector<vpRingExtrinsics> &vpProximityArray::getExtrinsics() const
{
  if (!m_data->ring)
    throw vpProximityException(vpProximityException::badParameter,
                               "vpProximityArray::getExtrinsics: the array was not built from ring extrinsics "
                               "(use getSensors())");
  return m_data->rings;
}

vpProximityArray vpProximityArray::withExtrinsics(const std::vector<vpRingExtrinsics> &extrinsics) const
{
  if (extrinsics.size() != size()) {
    std::ostringstream os;
    os << "vpProximityArray::withExtrinsics: " << extrinsics.size() << " sensors given, the array has " << size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  return vpProximityArray(extrinsics, m_data->C);
}

vpProximityArray vpProximityArray::withSensors(const std::vector<vpThinFieldSensor> &sensors) const
{
  if (sensors.size() != size()) {
    std::ostringstream os;
    os << "vpProximityArray::withSensors: " << sensors.size() << " sensors given, the array has " << size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  return vpProximityArray(sensors, m_data->C);
}

vpColVector vpProximityArray::measure(const vpPlane &ePlane) const
{
  vpColVector delta(size());
  for (unsigned int i = 0; i < size(); ++i) {
    const std::optional<double> d = getSensor(i).measure(ePlane);
    if (!d) {
      std::ostringstream os;
      os << "vpProximityArray::measure: the ray of sensor " << i + 1 << " (numbered from 1) does not hit the plane (A,B,C,D) = ("
         << ePlane.getA() << ", " << ePlane.getB() << ", " << ePlane.getC() << ", " << ePlane.getD() << ")";
      throw vpProximityException(vpProximityException::noIntersection, os.str());
    }
    delta[i] = *d;
  }
  return delta;
}

vpColVector vpProximityArray::desiredReadings(double distance) const
{
  if (!std::isfinite(distance) || !(distance > 0.0)) {
    std::ostringstream os;
    os << "vpProximityArray::desiredReadings: distance = " << distance << " m, must be finite and > 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  // Plane y = -distance in F_E: n_T = (0,1,0), D = distance.
  return measure(vpPlane(0.0, 1.0, 0.0, distance));
}

vpColVector vpProximityArray::error(const vpColVector &delta, const vpColVector &delta_star) const
{
  if (delta.size() != size() || delta_star.size() != size()) {
    std::ostringstream os;
    os << "vpProximityArray::error: delta (" << delta.size() << ") and delta* (" << delta_star.size()
       << ") must have N = " << size() << " entries";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  vpProximity::Vec3 e;
  vpProximityKernel::taskError(geometry(), delta.data, delta_star.data, e);
  vpColVector out(3);
  for (unsigned int i = 0; i < 3; ++i)
    out[i] = e(i);
  return out;
}

void vpProximityArray::error(const vpColVector &delta, const vpColVector &delta_star, vpProximity::Vec3 &e) const
{
  if (delta.size() != size() || delta_star.size() != size()) {
    std::ostringstream os;
    os << "vpProximityArray::error: delta (" << delta.size() << ") and delta* (" << delta_star.size()
       << ") must have N = " << size() << " entries";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  vpProximityKernel::taskError(geometry(), delta.data, delta_star.data, e);  // eq. (6)/(9)
}

vpMatrix vpProximityArray::interactionMatrix(const vpColVector &delta, const vpColVector &eN_T) const
{
  if (delta.size() != size()) {
    std::ostringstream os;
    os << "vpProximityArray::interactionMatrix: delta has " << delta.size() << " entries, must be N = " << size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  checkNormal(eN_T, "vpProximityArray::interactionMatrix");
  const vpProximityKernel::Vec3 n(eN_T[0], eN_T[1], eN_T[2]);
  vpProximityKernel::Reduced r;
  int bad = -1;
  const vpProximityKernel::Status st = vpProximityKernel::reduce(geometry(), delta.data, n, r, &bad);
  vpproxdetail::throwIfError(st, "vpProximityArray::interactionMatrix", geometry(), n, bad, delta.data);
  vpProximityKernel::Mat36 L;
  vpProximityKernel::interaction(r, L);
  vpMatrix out(3, 6);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int k = 0; k < 6; ++k)
      out[i][k] = L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
  return out;
}
