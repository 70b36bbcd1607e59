// SPDX-License-Identifier: GPL-2.0-or-later
// Thin-field range finder, Thomas & Chaumette RA-L 2023 section II, eq. (1)-(5).
#include <visp_proximity/vpThinFieldSensor.h>

#include <cmath>
#include <sstream>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityTypes.h>

namespace
{
void check3(const vpColVector &v, const char *name)
{
  if (v.size() != 3) {
    std::ostringstream os;
    os << "vpThinFieldSensor: " << name << " must be a 3-vector, got size " << v.size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  for (unsigned int i = 0; i < 3; ++i)
    if (!std::isfinite(v[i])) {
      std::ostringstream os;
      os << "vpThinFieldSensor: " << name << "[" << i << "] = " << v[i] << " is not finite";
      throw vpProximityException(vpProximityException::badParameter, os.str());
    }
}

void checkNormal(const vpColVector &n, const char *where)
{
  if (n.size() != 3) {
    std::ostringstream os;
    os << where << ": normal n_T must be a 3-vector, got size " << n.size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const double norm = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  if (!std::isfinite(norm) || !(std::fabs(norm - 1.0) <= vpProximity::kNormalUnitTolerance)) {
    std::ostringstream os;
    os << where << ": normal n_T = (" << n[0] << ", " << n[1] << ", " << n[2] << ") has norm " << norm
       << ", must be finite and unit within " << vpProximity::kNormalUnitTolerance;
    throw vpProximityException(vpProximityException::invalidNormal, os.str());
  }
}

inline double dot3(const vpColVector &a, const vpColVector &b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
}  // namespace

vpThinFieldSensor::vpThinFieldSensor(const vpColVector &eS, const vpColVector &eN_S)
{
  check3(eS, "origin S");
  check3(eN_S, "axis n_S");
  const double norm = std::sqrt(dot3(eN_S, eN_S));
  if (!(std::fabs(norm - 1.0) <= vpProximity::kAxisUnitTolerance)) {
    std::ostringstream os;
    os.precision(17);
    os << "vpThinFieldSensor: axis n_S has norm " << norm << ", must be unit within " << vpProximity::kAxisUnitTolerance;
    throw vpProximityException(vpProximityException::axisNotUnit, os.str());
  }
  m_eS = eS;
  m_eN_S = eN_S;
}

vpThinFieldSensor vpThinFieldSensor::fromRing(double r, double d, double alpha)
{
  if (!std::isfinite(r) || !std::isfinite(d) || !std::isfinite(alpha) || r < 0.0) {
    std::ostringstream os;
    os << "vpThinFieldSensor::fromRing: (r, d, alpha) = (" << r << ", " << d << ", " << alpha
       << ") must be finite with r >= 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  // eq. (8): S = (r cos a, r sin a, d), n_S = (cos a, sin a, 0)
  vpColVector S(3), n(3);
  S[0] = r * std::cos(alpha);
  S[1] = r * std::sin(alpha);
  S[2] = d;
  n[0] = std::cos(alpha);
  n[1] = std::sin(alpha);
  n[2] = 0.0;
  return vpThinFieldSensor(S, n);
}

std::optional<double> vpThinFieldSensor::measure(const vpPlane &ePlane) const
{
  // Ray x = S + t n_S, t >= 0, on {x : n_T . x + D = 0}.
  const double nx = ePlane.getA(), ny = ePlane.getB(), nz = ePlane.getC(), D = ePlane.getD();
  const double c = nx * m_eN_S[0] + ny * m_eN_S[1] + nz * m_eN_S[2];
  const double num = -(nx * m_eS[0] + ny * m_eS[1] + nz * m_eS[2] + D);
  if (!std::isfinite(c) || !std::isfinite(num) || std::fabs(c) < 1e-12)
    return std::nullopt;
  const double t = num / c;
  if (!std::isfinite(t) || t < 0.0)
    return std::nullopt;
  return t;
}

vpRowVector vpThinFieldSensor::interaction(double delta, const vpColVector &eN_T) const
{
  // H(S): evaluate the screw at P = S.
  return interactionAt(delta, eN_T, m_eS);
}

vpRowVector vpThinFieldSensor::interactionAt(double delta, const vpColVector &eN_T, const vpColVector &eP) const
{
  checkNormal(eN_T, "vpThinFieldSensor::interaction");
  check3(eP, "point P");
  if (!std::isfinite(delta)) {
    std::ostringstream os;
    os << "vpThinFieldSensor::interaction: reading delta = " << delta << " is not finite";
    throw vpProximityException(vpProximityException::noIntersection, os.str());
  }
  const double c = dot3(eN_T, m_eN_S);
  if (!(c < -vpProximity::kMinFacing)) {
    std::ostringstream os;
    os << "vpThinFieldSensor::interaction: n_T . n_S = " << c << ", must be < -"
       << vpProximity::kMinFacing << " (sensor axis parallel to or facing away from the plane)";
    throw vpProximityException(vpProximityException::sensorNotFacing, os.str());
  }
  // eq. (4): u = -n_T / (n_T . n_S), H(S) = delta n_S x u
  const vpColVector u = eN_T * (-1.0 / c);
  vpColVector H = vpColVector::crossProd(m_eN_S * delta, u);
  // eq. (5) shifting law: H(P) = H(S) + PS x u, PS = S - P
  const vpColVector PS = m_eS - eP;
  H += vpColVector::crossProd(PS, u);
  vpRowVector L(6);
  for (unsigned int k = 0; k < 3; ++k) {
    L[k] = u[k];
    L[k + 3] = H[k];
  }
  return L;
}
