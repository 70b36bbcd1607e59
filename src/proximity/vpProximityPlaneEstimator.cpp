// SPDX-License-Identifier: GPL-2.0-or-later
// Plane estimate from the array's readings: hit points m_Si of eq. (8), exact plane (N = 3) or
// total least squares (N >= 4). Thomas & Chaumette RA-L 2023, section II.
#include <visp_proximity/vpProximityPlaneEstimator.h>

#include <cmath>
#include <sstream>

#include <Eigen/Eigenvalues>

#include <visp_proximity/vpProximityException.h>
#include "vpProximityKernel.h"

namespace
{
using vpProximityKernel::Mat3;
using vpProximityKernel::Mat3N;
using vpProximityKernel::Vec3;

// kappa of the class description: sqrt(sum_{i<j} |q_i x q_j|^2) / sum_i |q_i|^2 for the centred
// points q_i (columns of Q). 0 when all points coincide.
double collinearity(const Mat3N &Q)
{
  const Eigen::Index n = Q.cols();
  double num = 0.0, den = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    den += Q.col(i).squaredNorm();
    for (Eigen::Index j = i + 1; j < n; ++j)
      num += Q.col(i).cross(Q.col(j)).squaredNorm();
  }
  return den > 0.0 ? std::sqrt(num) / den : 0.0;
}

// Unit normal of the total-least-squares plane of the centred points Q (N >= 4): smallest
// eigenvector of S = Q Q^T, found as the smallest eigenvector of the 2x2 scatter of Q projected on
// the plane orthogonal to the principal direction u (accurate for nearly collinear points, where
// the two small eigenvalues of S are lost in the rounding of its large one).
Vec3 tlsNormal(const Mat3N &Q)
{
  const Mat3 S = Q * Q.transpose();
  const Eigen::SelfAdjointEigenSolver<Mat3> es3(S);  // eigenvalues in increasing order
  const Vec3 u = es3.eigenvectors().col(2);
  const Vec3 b1 = u.unitOrthogonal();
  const Vec3 b2 = u.cross(b1);
  Eigen::Matrix2d S2 = Eigen::Matrix2d::Zero();
  for (Eigen::Index i = 0; i < Q.cols(); ++i) {
    const Eigen::Vector2d p(b1.dot(Q.col(i)), b2.dot(Q.col(i)));
    S2.noalias() += p * p.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es2(S2);
  const Eigen::Vector2d w = es2.eigenvectors().col(0);
  return (w(0) * b1 + w(1) * b2).normalized();
}
}  // namespace

vpProximityPlaneEstimator::vpProximityPlaneEstimator(const vpProximityArray &array)
    : m_n(array.geometry().n), m_origins(array.geometry().origins), m_axes(array.geometry().axes)
{
}

vpProximityPlaneEstimator::vpProximityPlaneEstimator(const std::vector<vpThinFieldSensor> &sensors)
{
  const std::size_t n = sensors.size();
  if (n < 3 || n > static_cast<std::size_t>(vpProximityArray::kMaxSensors)) {
    std::ostringstream os;
    os << "vpProximityPlaneEstimator: number of sensors N = " << n << ", must be in [3, "
       << vpProximityArray::kMaxSensors << "]";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  m_n = static_cast<int>(n);
  m_origins.resize(3, m_n);
  m_axes.resize(3, m_n);
  for (int j = 0; j < m_n; ++j) {
    const vpColVector &S = sensors[static_cast<std::size_t>(j)].getOrigin();
    const vpColVector &a = sensors[static_cast<std::size_t>(j)].getAxis();
    m_origins.col(j) << S[0], S[1], S[2];
    m_axes.col(j) << a[0], a[1], a[2];
  }
}

vpProximityPlaneEstimator::Status vpProximityPlaneEstimator::fit(const vpColVector &delta, Vec3 &n, double &D,
                                                                 double &residual, double &kappa, int &bad) const
{
  bad = -1;
  kappa = 0.0;
  if (delta.size() != static_cast<unsigned int>(m_n))
    return BAD_DIMENSION;
  for (int i = 0; i < m_n; ++i) {
    const double d = delta[static_cast<unsigned int>(i)];
    if (!std::isfinite(d) || d < 0.0) {
      bad = i;
      return NOT_A_HIT;
    }
  }
  // eq. (8): m_Si = S_i + delta_i n_Si (F_E), then centred on their centroid c.
  Mat3N Q(3, m_n);
  Vec3 c = Vec3::Zero();
  for (int i = 0; i < m_n; ++i) {
    Q.col(i) = m_origins.col(i) + delta[static_cast<unsigned int>(i)] * m_axes.col(i);
    c += Q.col(i);
  }
  c /= static_cast<double>(m_n);
  for (int i = 0; i < m_n; ++i)
    Q.col(i) -= c;

  kappa = collinearity(Q);
  if (!(kappa >= kCollinearTolerance))
    return COLLINEAR_HITS;

  if (m_n == 3) {
    // (m_2 - m_1) x (m_3 - m_1) = 3 q_1 x q_2 (the centroid cancels): exact plane.
    n = (Q.col(1) - Q.col(0)).cross(Q.col(2) - Q.col(0)).normalized();
  } else {
    n = tlsNormal(Q);
  }
  // Toward the sensors: sum_i n . n_Si < 0.
  if (n.dot(m_axes.rowwise().sum()) > 0.0)
    n = -n;
  D = -n.dot(c);  // the plane passes through the centroid
  if (m_n == 3) {
    residual = 0.0;
  } else {
    double ss = 0.0;  // sum_i (n . m_i + D)^2 = sum_i (n . q_i)^2
    for (int i = 0; i < m_n; ++i) {
      const double r = n.dot(Q.col(i));
      ss += r * r;
    }
    residual = std::sqrt(ss / m_n);
  }
  return OK;
}

vpProximityPlaneEstimator::Status vpProximityPlaneEstimator::estimate(const vpColVector &delta,
                                                                      vpProximityPlaneFit &out) const
{
  Vec3 n;
  double D = 0.0, residual = 0.0, kappa = 0.0;
  int bad = -1;
  const Status st = fit(delta, n, D, residual, kappa, bad);
  if (st != OK)
    return st;
  if (out.normal.size() != 3)
    out.normal.resize(3, false);
  for (unsigned int k = 0; k < 3; ++k)
    out.normal[k] = n(static_cast<Eigen::Index>(k));
  out.distance = D;
  out.residual = residual;
  out.nPoints = static_cast<unsigned int>(m_n);
  return OK;
}

vpProximityPlaneFit vpProximityPlaneEstimator::estimate(const vpColVector &delta) const
{
  Vec3 n;
  double D = 0.0, residual = 0.0, kappa = 0.0;
  int bad = -1;
  const Status st = fit(delta, n, D, residual, kappa, bad);
  if (st != OK) {
    std::ostringstream os;
    os.precision(10);
    os << "vpProximityPlaneEstimator::estimate: ";
    int code = vpProximityException::badParameter;
    switch (st) {
    case BAD_DIMENSION:
      code = vpProximityException::badDimension;
      os << "delta has " << delta.size() << " entries, must be N = " << m_n;
      break;
    case NOT_A_HIT:
      code = vpProximityException::noIntersection;
      os << "reading delta[" << bad << "] (sensor " << bad + 1 << " numbered from 1) = "
         << delta[static_cast<unsigned int>(bad)] << " m, must be finite and >= 0 (a hit in front of the sensor)";
      break;
    case COLLINEAR_HITS:
      code = vpProximityException::degenerateGeometry;
      os << "the " << m_n << " hit points m_Si = S_i + delta_i n_Si are collinear: kappa = " << kappa
         << ", must be >= " << kCollinearTolerance << " (no unique plane)";
      break;
    case OK:
      break;
    }
    throw vpProximityException(code, os.str());
  }
  vpProximityPlaneFit out;
  for (unsigned int k = 0; k < 3; ++k)
    out.normal[k] = n(static_cast<Eigen::Index>(k));
  out.distance = D;
  out.residual = residual;
  out.nPoints = static_cast<unsigned int>(m_n);
  return out;
}

const char *vpProximityPlaneEstimator::toString(Status s)
{
  switch (s) {
  case OK:
    return "ok";
  case NOT_A_HIT:
    return "a reading is not finite or is negative (no hit in front of the sensor)";
  case COLLINEAR_HITS:
    return "the hit points are collinear (kappa < kCollinearTolerance): no unique plane";
  case BAD_DIMENSION:
    return "readings size differs from the number of sensors";
  }
  return "unknown status";
}
