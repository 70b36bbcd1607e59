// Proximity-based servo, Thomas & Chaumette RA-L 2023, eq. (12), (19)-(21).
#include <visp_proximity/vpServoProximity.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include <visp_proximity/vpProximityException.h>

#include "vpProximityErrors.h"

namespace
{
template <typename M> vpMatrix toVp(const M &m)
{
  vpMatrix out(static_cast<unsigned int>(m.rows()), static_cast<unsigned int>(m.cols()));
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j)
      out[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = m(i, j);
  return out;
}
}  // namespace

vpServoProximity::vpServoProximity(const vpProximityArray &array) : m_array(array) {}

void vpServoProximity::setLambda(double lambda)
{
  if (!std::isfinite(lambda) || !(lambda > 0.0)) {
    std::ostringstream os;
    os << "vpServoProximity::setLambda: gain lambda = " << lambda << " 1/s, must be finite and > 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  m_constantGain = true;
  m_lambdaConst = lambda;
}

void vpServoProximity::setLambda(const vpAdaptiveGain &gain)
{
  const double g0 = gain.value(0.0), ginf = gain.limitValue();
  if (!std::isfinite(g0) || !std::isfinite(ginf) || !(g0 > 0.0) || !(ginf > 0.0)) {
    std::ostringstream os;
    os << "vpServoProximity::setLambda: adaptive gain lambda(0) = " << g0 << ", lambda(inf) = " << ginf
       << ", both must be finite and > 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  m_constantGain = false;
  m_gain = gain;
}

void vpServoProximity::setDesiredReadings(const vpColVector &delta_star)
{
  if (delta_star.size() != m_array.size()) {
    std::ostringstream os;
    os << "vpServoProximity::setDesiredReadings: delta* has " << delta_star.size() << " entries, must be N = "
       << m_array.size();
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  for (unsigned int i = 0; i < delta_star.size(); ++i)
    if (!std::isfinite(delta_star[i])) {
      std::ostringstream os;
      os << "vpServoProximity::setDesiredReadings: delta*[" << i << "] = " << delta_star[i] << " is not finite";
      throw vpProximityException(vpProximityException::badParameter, os.str());
    }
  m_deltaStar = delta_star;
  m_deltaStarK.resize(static_cast<Eigen::Index>(delta_star.size()));
  for (unsigned int i = 0; i < delta_star.size(); ++i)
    m_deltaStarK(static_cast<Eigen::Index>(i)) = delta_star[i];
  m_hasDesired = true;
}

void vpServoProximity::setDesiredDistance(double distance) { setDesiredReadings(m_array.desiredReadings(distance)); }

void vpServoProximity::computeControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &v)
{
  namespace K = vpProximityKernel;
  const K::Geometry &g = m_array.geometry();
  if (delta.size() != static_cast<unsigned int>(g.n) || eN_T.size() != 3) {
    std::ostringstream os;
    os << "vpServoProximity::computeControlLaw: delta has " << delta.size() << " entries (must be N = " << g.n
       << "), n_T has " << eN_T.size() << " (must be 3)";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  if (!m_hasDesired)
    throw vpProximityException(vpProximityException::badParameter,
                               "vpServoProximity::computeControlLaw: desired readings not set "
                               "(call setDesiredReadings or setDesiredDistance)");
  const K::Vec3 n(eN_T.data[0], eN_T.data[1], eN_T.data[2]);
  const double *at = (m_at == CURRENT) ? delta.data : m_deltaStarK.data();
  // eq. (6)/(9), (7)/(10), (19)-(21) in one pass
  int bad = -1;
  K::Status st = K::controlStep(g, at, delta.data, m_deltaStarK.data(), n, m_step, &bad);
  if (st == K::Status::Ok && m_at == DESIRED) {
    // Readings must be finite even when L_e is taken at delta* (controlStep() checked those at 'at').
    for (int j = 0; j < g.n; ++j)
      if (!std::isfinite(delta.data[j])) {
        st = K::Status::NonFinite;
        bad = j;
        at = delta.data;
        break;
      }
  }
  if (st == K::Status::Singular) {
    double scale = 0.0;
    K::lValue(m_step.reduced, &scale);
    vpproxdetail::throwIfError(st, "vpServoProximity::computeControlLaw", g, n, -1, at, m_step.l, scale);
  }
  if (st != K::Status::Ok)
    vpproxdetail::throwIfError(st, "vpServoProximity::computeControlLaw", g, n, bad, at);
  m_usedPlus = m_law == CLASSICAL_PSEUDO_INVERSE;

  // gain: constant, or adaptive in ||e||_inf (as vpServo; computed here to avoid vpColVector temporaries)
  m_lambdaValue = m_constantGain ? m_lambdaConst : m_gain.value(m_step.e.cwiseAbs().maxCoeff());

  const K::Vec6 vk = -m_lambdaValue * (inverse() * m_step.e);  // eq. (12) / v = -lambda L^- e
  if (!vk.allFinite()) {
    std::ostringstream os;
    os << "vpServoProximity::computeControlLaw: velocity not finite (lambda = " << m_lambdaValue << ", l = " << m_step.l
       << "): degenerate input";
    throw vpProximityException(vpProximityException::degenerateGeometry, os.str());
  }
  if (v.size() != 6)
    v.resize(6, false);
  for (int k = 0; k < 6; ++k)
    v.data[k] = vk(k);
}

vpColVector vpServoProximity::computeControlLaw(const vpColVector &delta, const vpColVector &eN_T)
{
  vpColVector v(6);
  computeControlLaw(delta, eN_T, v);
  return v;
}

vpColVector vpServoProximity::getError() const
{
  vpColVector e(3);
  for (unsigned int i = 0; i < 3; ++i)
    e[i] = m_step.e(static_cast<Eigen::Index>(i));
  return e;
}

vpMatrix vpServoProximity::getInteractionMatrix() const { return toVp(m_step.L); }
vpMatrix vpServoProximity::getInverse() const { return toVp(inverse()); }
vpMatrix vpServoProximity::getGeneralizedInverse() const { return toVp(m_step.Lminus); }

void vpServoProximity::print(std::ostream &os) const
{
  os << "vpServoProximity: " << m_array.size() << " sensors, law "
     << (m_law == CLASSICAL_PSEUDO_INVERSE ? "classical v = -lambda L^+ e (eq. 12)"
                                           : "new v = -lambda L^- e (eq. 20)")
     << ", L_e at " << (m_at == CURRENT ? "current" : "desired") << " readings\n";
  if (m_constantGain)
    os << "  gain: constant " << m_lambdaConst << "\n";
  else
    os << "  gain: adaptive " << m_gain << "\n";
  os << "  lambda (last step) = " << m_lambdaValue << "\n";
  os << "  delta* = " << (m_hasDesired ? "" : "(not set)");
  for (unsigned int i = 0; i < m_deltaStar.size(); ++i)
    os << m_deltaStar[i] << (i + 1 < m_deltaStar.size() ? " " : "");
  os << "\n  e = " << m_step.e.transpose() << "\n  L_e =\n" << m_step.L << "\n  inverse used =\n" << inverse() << "\n";
}

void vpServoProximity::print() const { print(std::cout); }
