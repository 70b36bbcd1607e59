// Proximity array, Thomas & Chaumette RA-L 2023, Fig. 2, eq. (6)-(11), Table I.
#include <visp_proximity/vpProximityArray.h>

#include <cmath>
#include <sstream>

#include <Eigen/SVD>

#include <visp3/core/vpMath.h>

#include <visp_proximity/vpProximityException.h>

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

vpProximityArray::vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics, const vpMatrix &C)
    : m_extrinsics(extrinsics), m_C(C)
{
  const std::size_t n = extrinsics.size();
  if (n < 3 || n > static_cast<std::size_t>(kMaxSensors)) {
    std::ostringstream os;
    os << "vpProximityArray: number of sensors N = " << n << ", must be in [3, " << kMaxSensors << "]";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  for (std::size_t i = 0; i < n; ++i) {
    const vpRingExtrinsics &x = extrinsics[i];
    if (!std::isfinite(x.r) || !std::isfinite(x.d) || !std::isfinite(x.alpha) || x.r < 0.0) {
      std::ostringstream os;
      os << "vpProximityArray: sensor " << i + 1 << " (numbered from 1) extrinsics (r, d, alpha) = (" << x.r << ", " << x.d << ", "
         << x.alpha << "), must be finite with r >= 0 (m, m, rad)";
      throw vpProximityException(vpProximityException::badParameter, os.str());
    }
  }
  checkC(C, static_cast<unsigned int>(n));
  m_geometry.n = static_cast<int>(n);
  m_geometry.origins.resize(3, static_cast<Eigen::Index>(n));
  m_geometry.axes.resize(3, static_cast<Eigen::Index>(n));
  m_geometry.C.resize(3, static_cast<Eigen::Index>(n));
  for (std::size_t j = 0; j < n; ++j) {
    const vpRingExtrinsics &x = extrinsics[j];
    const double ca = std::cos(x.alpha), sa = std::sin(x.alpha);
    const Eigen::Index jj = static_cast<Eigen::Index>(j);
    m_geometry.origins.col(jj) << x.r * ca, x.r * sa, x.d;  // eq. (8)
    m_geometry.axes.col(jj) << ca, sa, 0.0;
    for (unsigned int i = 0; i < 3; ++i)
      m_geometry.C(i, jj) = C[i][static_cast<unsigned int>(j)];
  }
  m_geometry.identityC = n == 3 && m_geometry.C.isIdentity(0.0);  // exactly I_3: eq. (8), see Geometry
}

vpProximityArray::vpProximityArray(const std::vector<vpRingExtrinsics> &extrinsics)
    : vpProximityArray(extrinsics, identity3(extrinsics.size()))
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

vpThinFieldSensor vpProximityArray::getSensor(unsigned int i) const
{
  if (i >= size()) {
    std::ostringstream os;
    os << "vpProximityArray::getSensor: index " << i << " out of range [0, " << size() << ")";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const vpRingExtrinsics &x = m_extrinsics[i];
  return vpThinFieldSensor::fromRing(x.r, x.d, x.alpha);
}

vpProximityArray vpProximityArray::withExtrinsics(const std::vector<vpRingExtrinsics> &extrinsics) const
{
  if (extrinsics.size() != m_extrinsics.size()) {
    std::ostringstream os;
    os << "vpProximityArray::withExtrinsics: " << extrinsics.size() << " sensors given, the array has "
       << m_extrinsics.size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  return vpProximityArray(extrinsics, m_C);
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
  vpProximityKernel::Vec3 e;
  vpProximityKernel::taskError(m_geometry, delta.data, delta_star.data, e);
  vpColVector out(3);
  for (unsigned int i = 0; i < 3; ++i)
    out[i] = e(i);
  return out;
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
  const vpProximityKernel::Status st = vpProximityKernel::reduce(m_geometry, delta.data, n, r, &bad);
  vpproxdetail::throwIfError(st, "vpProximityArray::interactionMatrix", m_geometry, n, bad, delta.data);
  vpProximityKernel::Mat36 L;
  vpProximityKernel::interaction(r, L);
  vpMatrix out(3, 6);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int k = 0; k < 6; ++k)
      out[i][k] = L(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k));
  return out;
}
