// SPDX-License-Identifier: GPL-2.0-or-later
// Proximity-based servo, Thomas & Chaumette RA-L 2023, eq. (12), (19)-(21); joint-space laws and
// secondary tasks as vpServo's eye-in-hand laws (see vpServoProximity.h for the equations).
#include <visp_proximity/vpServoProximity.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include <Eigen/Eigenvalues>

#include <visp_proximity/vpProximityException.h>
#include "vpProximityKernel.h"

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
  m_hasDesiredNormal = false;
  m_nStar.setZero();
}

void vpServoProximity::setDesiredReadings(const vpColVector &delta_star, const vpColVector &eN_T_star)
{
  if (eN_T_star.size() != 3) {
    std::ostringstream os;
    os << "vpServoProximity::setDesiredReadings: n*_T has " << eN_T_star.size() << " entries, must be 3";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const vpProximity::Vec3 n(eN_T_star[0], eN_T_star[1], eN_T_star[2]);
  if (vpProximityKernel::checkNormal(n) != vpProximityKernel::Status::Ok) {
    std::ostringstream os;
    os << "vpServoProximity::setDesiredReadings: n*_T = (" << n(0) << ", " << n(1) << ", " << n(2) << ") has norm "
       << n.norm() << ", must be finite and unit within " << vpProximity::kNormalUnitTolerance;
    throw vpProximityException(vpProximityException::invalidNormal, os.str());
  }
  setDesiredReadings(delta_star);
  m_nStar = n;
  m_hasDesiredNormal = true;
}

void vpServoProximity::setDesiredDistance(double distance)
{
  vpColVector n(3, 0.0);
  n[1] = 1.0;  // the plane y = -distance of desiredReadings(), n*_T = (0, 1, 0)
  setDesiredReadings(m_array.desiredReadings(distance), n);
}

EIGEN_ALWAYS_INLINE void vpServoProximity::primaryStep(const vpColVector &delta, const vpColVector &eN_T,
                                                              const char *where)
{
  namespace K = vpProximityKernel;
  const K::Geometry &g = m_array.geometry();
  if (delta.size() != static_cast<unsigned int>(g.n) || eN_T.size() != 3) {
    std::ostringstream os;
    os << where << ": delta has " << delta.size() << " entries (must be N = " << g.n << "), n_T has " << eN_T.size()
       << " (must be 3)";
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  if (!m_hasDesired)
    throw vpProximityException(vpProximityException::badParameter,
                               std::string(where) + ": desired readings not set "
                                                    "(call setDesiredReadings or setDesiredDistance)");
  // L_e at (delta, n^_T) (CURRENT) or at (delta*, n*_T) (DESIRED; n^_T when n*_T was not given)
  const bool desired = m_at == DESIRED;
  const K::Vec3 n = (desired && m_hasDesiredNormal) ? m_nStar : K::Vec3(eN_T.data[0], eN_T.data[1], eN_T.data[2]);
  const double *at = desired ? m_deltaStarK.data() : delta.data;
  // eq. (6)/(9), (7)/(10), (19)-(21) in one pass
  int bad = -1;
  K::Status st = K::controlStep(g, at, delta.data, m_deltaStarK.data(), n, m_step, &bad);
  if (st == K::Status::Ok && desired) {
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
    vpproxdetail::throwIfError(st, where, g, n, -1, at, m_step.l, scale);
  }
  if (st != K::Status::Ok)
    vpproxdetail::throwIfError(st, where, g, n, bad, at);
  m_usedPlus = m_law == CLASSICAL_PSEUDO_INVERSE;

  // gain: constant, or adaptive in ||e||_inf (as vpServo; computed here to avoid vpColVector temporaries)
  m_lambdaValue = m_constantGain ? m_lambdaConst : m_gain.value(m_step.e.cwiseAbs().maxCoeff());
}

void vpServoProximity::computeControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &v)
{
  primaryStep(delta, eN_T, "vpServoProximity::computeControlLaw");
  const vpProximity::Vec6 vk = -m_lambdaValue * (inverse() * m_step.e);  // eq. (12) / v = -lambda L^- e
  if (!vk.allFinite()) {
    std::ostringstream os;
    os << "vpServoProximity::computeControlLaw: velocity not finite (lambda = " << m_lambdaValue << ", l = " << m_step.l
       << "): overflow of the inputs";
    throw vpProximityException(vpProximityException::nonFinite, os.str());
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

// ---------------------------------------------------------------- joint space
namespace
{
// Inverse of the symmetric positive semi-definite G (3x3 or 6x6) by its eigen-decomposition, or
// false when its smallest eigenvalue is below (kRankThreshold)^2 times its largest: for G = A A^T
// the singular values of A are the square roots of G's eigenvalues, so this is the relative
// singular-value threshold of vpServo's pseudo-inverse (1e-6). Fixed size: no heap.
constexpr double kRankThreshold = 1e-6;
template <int D> bool invertGram(const Eigen::Matrix<double, D, D> &G, Eigen::Matrix<double, D, D> &Ginv, double &ratio)
{
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, D, D>> es(G);
  if (es.info() != Eigen::Success)
    return false;
  const auto &ev = es.eigenvalues();  // ascending
  const double lo = ev(0), hi = ev(D - 1);
  ratio = (hi > 0.0 && lo > 0.0) ? std::sqrt(lo / hi) : 0.0;  // sigma_min / sigma_max of A
  if (!std::isfinite(hi) || !(hi > 0.0) || !(lo > kRankThreshold * kRankThreshold * hi))
    return false;
  Ginv.noalias() = es.eigenvectors() * ev.cwiseInverse().asDiagonal() * es.eigenvectors().transpose();
  return true;
}

void writeQ(const vpProximity::VecQ &x, vpColVector &out)
{
  if (out.size() != static_cast<unsigned int>(x.size()))
    out.resize(static_cast<unsigned int>(x.size()), false);
  for (Eigen::Index i = 0; i < x.size(); ++i)
    out.data[i] = x(i);
}

// Saturation in the null space (Flacco, De Luca, Khatib, IEEE T-RO 2015, Algorithm 1 with task
// scaling) of the R-row task A qdot = A z within lo <= qdot <= hi: with the held joints (free[i]
// false) at qN, qdot(s) = b + s a, a = Af^+ A z, b = qN + zf - Af^+ (A qN + Af zf), Af = A with the
// held joints' columns zeroed, zf = z on the free joints; then A qdot(s) = s A z whenever rank Af = R.
// Returns the largest s in [0, 1] found (-1: none keeps even s = 0) and writes its qdot and held set.
template <int R>
double saturateInNullSpace(const Eigen::Matrix<double, R, Eigen::Dynamic, 0, R, vpProximity::kMaxJoints> &A,
                           const vpProximity::VecQ &z, const vpProximity::VecQ &lo, const vpProximity::VecQ &hi,
                           vpProximity::VecQ &qdot, bool *held)
{
  using MatRQ = Eigen::Matrix<double, R, Eigen::Dynamic, 0, R, vpProximity::kMaxJoints>;
  using VecR = Eigen::Matrix<double, R, 1>;
  using MatR = Eigen::Matrix<double, R, R>;
  const int n = static_cast<int>(z.size());
  const VecR xd = A.lazyProduct(z);
  bool free[vpProximity::kMaxJoints], bestFree[vpProximity::kMaxJoints];
  for (int i = 0; i < n; ++i) free[i] = true;
  vpProximity::VecQ qN = vpProximity::VecQ::Zero(n), bestQN = qN, a(n), b(n), zf(n);
  MatRQ Af(R, n);
  auto solve = [&]() {
    for (int i = 0; i < n; ++i) {
      if (free[i])
        Af.col(i) = A.col(i);
      else
        Af.col(i).setZero();
      zf(i) = free[i] ? z(i) : 0.0;
    }
    MatR Ginv;
    double ratio = 0.0;
    if (!invertGram<R>(Af.lazyProduct(Af.transpose()), Ginv, ratio)) return false;  // rank Af < R
    const VecR rest = A.lazyProduct(qN) + Af.lazyProduct(zf);
    a.noalias() = Af.transpose().lazyProduct(Ginv.lazyProduct(xd));
    b.noalias() = qN + zf - Af.transpose().lazyProduct(Ginv.lazyProduct(rest));
    return true;
  };
  auto tol = [&](int i) { return 1e-12 * (1.0 + std::fabs(lo(i)) + std::fabs(hi(i))); };
  // the largest s in [0, 1] with lo <= b + s a <= hi for every joint, or -1 when there is none
  auto scale = [&]() {
    double sLo = 0.0, sHi = 1.0;
    for (int i = 0; i < n; ++i) {
      const double l = lo(i) - tol(i) - b(i), h = hi(i) + tol(i) - b(i);  // l <= s a_i <= h
      if (std::fabs(a(i)) <= 1e-15) {
        if (l > 0.0 || h < 0.0) return -1.0;
        continue;
      }
      sLo = std::max(sLo, (a(i) > 0.0 ? l : h) / a(i));
      sHi = std::min(sHi, (a(i) > 0.0 ? h : l) / a(i));
    }
    return sLo <= sHi ? sHi : -1.0;
  };
  // the free joint to hold: of those outside their bounds at s = 1, the first to cross its bound as
  // s grows from 0 (the most critical one), with that bound
  auto critical = [&](double &bound) {
    int best = -1;
    double first = HUGE_VAL;
    for (int i = 0; i < n; ++i) {
      if (!free[i]) continue;
      const double v = b(i) + a(i);
      const bool over = v > hi(i) + tol(i), under = v < lo(i) - tol(i);
      if (!over && !under) continue;
      const double edge = over ? hi(i) : lo(i);
      const double sc = (over ? b(i) > edge : b(i) < edge) ? -HUGE_VAL : (edge - b(i)) / a(i);
      if (sc < first) {
        first = sc;
        best = i;
        bound = edge;
      }
    }
    return best;
  };
  double bestS = -1.0;
  for (int iter = 0; iter <= n; ++iter) {
    if (!solve()) break;
    const double sc = scale();
    if (sc > bestS) {
      bestS = sc;
      bestQN = qN;
      for (int i = 0; i < n; ++i) bestFree[i] = free[i];
    }
    if (sc >= 1.0) break;  // every bound holds at s = 1: the task kept
    double bound = 0.0;
    const int c = critical(bound);
    if (c < 0) break;
    free[c] = false;  // held at the bound its velocity crosses
    qN(c) = bound;
  }
  if (bestS < 0.0) return -1.0;
  for (int i = 0; i < n; ++i) free[i] = bestFree[i];
  qN = bestQN;
  solve();
  qdot = b + std::min(bestS, 1.0) * a;
  for (int i = 0; i < n; ++i) {
    qdot(i) = std::min(std::max(qdot(i), lo(i)), hi(i));  // rounding only
    held[i] = !bestFree[i];
  }
  return std::min(bestS, 1.0);
}

Eigen::Map<const Eigen::VectorXd> mapQ(const vpColVector &v) { return {v.data, static_cast<Eigen::Index>(v.size())}; }
}  // namespace

void vpServoProximity::set_eJe(const vpMatrix &eJe)
{
  if (eJe.getRows() != 6 || eJe.getCols() < 1 || eJe.getCols() > kMaxJoints) {
    std::ostringstream os;
    os << "vpServoProximity::set_eJe: eJe is " << eJe.getRows() << "x" << eJe.getCols() << ", must be 6xn with 1 <= n <= "
       << kMaxJoints;
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
  const Eigen::Index n = static_cast<Eigen::Index>(eJe.getCols());
  if (m_joint.eJe.cols() != n)
    m_joint.eJe.resize(6, n);  // fixed maximum size: no heap
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < eJe.getCols(); ++j) {
      const double x = eJe[i][j];
      if (!std::isfinite(x)) {
        std::ostringstream os;
        os << "vpServoProximity::set_eJe: eJe(" << i << "," << j << ") = " << x << " is not finite";
        throw vpProximityException(vpProximityException::badParameter, os.str());
      }
      m_joint.eJe(i, j) = x;
    }
  m_joint.n = static_cast<int>(n);
  m_joint.hasJacobian = true;
}

void vpServoProximity::set_EVe(const vpVelocityTwistMatrix &EVe)
{
  for (unsigned int i = 0; i < 6; ++i)
    for (unsigned int j = 0; j < 6; ++j)
      m_joint.EVe(i, j) = EVe[i][j];
}

void vpServoProximity::set_EVe(const vpHomogeneousMatrix &EMe) { set_EVe(vpVelocityTwistMatrix(EMe)); }

void vpServoProximity::computeJointControlLaw(const vpColVector &delta, const vpColVector &eN_T, vpColVector &qdot)
{
  const char *where = "vpServoProximity::computeJointControlLaw";
  if (!m_joint.hasJacobian)
    throw vpProximityException(vpProximityException::badParameter,
                               std::string(where) + ": robot Jacobian not set (call set_eJe)");
  primaryStep(delta, eN_T, where);
  Joint &j = m_joint;
  const Eigen::Index n = j.n;
  j.W.resize(6, n);
  j.W.noalias() = j.EVe.lazyProduct(j.eJe);  // twist of F_E in F_E per joint velocity
  j.J.resize(3, n);
  j.J.noalias() = m_step.L.lazyProduct(j.W);  // de/dt = L_e W q_dot (eq. (1), (7)/(10))

  // J^+ = J^T (J J^T)^-1 (rank 3); P = I - J^+ J
  const vpProximity::Mat3 G = j.J.lazyProduct(j.J.transpose());
  vpProximity::Mat3 Ginv;
  double ratio = 0.0;
  if (!invertGram<3>(G, Ginv, ratio)) {
    std::ostringstream os;
    os << where << ": the task Jacobian J = L_e EVe eJe has sigma_min / sigma_max = " << ratio << ", must exceed "
       << kRankThreshold << " (rank J < 3: the robot cannot move the three features independently)";
    throw vpProximityException(vpProximityException::degenerateGeometry, os.str());
  }
  j.Jplus.resize(n, 3);
  j.Jplus.noalias() = j.J.transpose().lazyProduct(Ginv);
  j.P.resize(n, n);
  j.P.noalias() = -j.Jplus.lazyProduct(j.J);
  j.P.diagonal().array() += 1.0;

  j.Jinv.resize(n, 3);
  if (m_usedPlus) {
    j.Jinv = j.Jplus;  // classical: q_dot = -lambda J^+ e
  } else {
    // new: q_dot = -lambda W^+ L^- e, W^+ = W^T (W W^T)^-1 (rank W = 6)
    const vpProximity::Mat6 H = j.W.lazyProduct(j.W.transpose());
    vpProximity::Mat6 Hinv;
    if (!invertGram<6>(H, Hinv, ratio)) {
      std::ostringstream os;
      os << where << ": the new law in joint space needs rank(EVe eJe) = 6; sigma_min / sigma_max = " << ratio
         << ", must exceed " << kRankThreshold << " (n = " << n << " joints)";
      throw vpProximityException(vpProximityException::degenerateGeometry, os.str());
    }
    const vpProximity::Mat63 HinvLm = Hinv.lazyProduct(m_step.Lminus);
    j.Jinv.noalias() = j.W.transpose().lazyProduct(HinvLm);
  }
  j.WJinv.noalias() = j.W.lazyProduct(j.Jinv);
  const vpProximity::VecQ qk = -m_lambdaValue * j.Jinv.lazyProduct(m_step.e);
  if (!qk.allFinite() || !j.P.allFinite()) {
    std::ostringstream os;
    os << where << ": joint velocity not finite (lambda = " << m_lambdaValue << "): overflow of the inputs";
    throw vpProximityException(vpProximityException::nonFinite, os.str());
  }
  j.stepped = true;
  writeQ(qk, qdot);
}

vpColVector vpServoProximity::computeJointControlLaw(const vpColVector &delta, const vpColVector &eN_T)
{
  vpColVector qdot(static_cast<unsigned int>(m_joint.n));
  computeJointControlLaw(delta, eN_T, qdot);
  return qdot;
}

void vpServoProximity::checkJointVector(const vpColVector &v, const char *name, const char *where) const
{
  if (!m_joint.stepped)
    throw vpProximityException(vpProximityException::badParameter,
                               std::string(where) + ": call computeJointControlLaw() first (the projector is of its J)");
  if (v.size() != static_cast<unsigned int>(m_joint.n)) {
    std::ostringstream os;
    os << where << ": " << name << " has " << v.size() << " entries, must be n = " << m_joint.n;
    throw vpProximityException(vpProximityException::badDimension, os.str());
  }
}

void vpServoProximity::computeSecondaryTask(const vpColVector &de2dt, vpColVector &qdot2) const
{
  checkJointVector(de2dt, "de2/dt", "vpServoProximity::secondaryTask");
  const vpProximity::VecQ x = m_joint.P.lazyProduct(mapQ(de2dt));  // P de2/dt
  writeQ(x, qdot2);
}

vpColVector vpServoProximity::secondaryTask(const vpColVector &de2dt) const
{
  vpColVector out(de2dt.size());
  computeSecondaryTask(de2dt, out);
  return out;
}

vpColVector vpServoProximity::secondaryTask(const vpColVector &e2, const vpColVector &de2dt) const
{
  vpColVector out(de2dt.size());
  computeSecondaryTask(e2, de2dt, out);
  return out;
}

void vpServoProximity::computeSecondaryTask(const vpColVector &e2, const vpColVector &de2dt, vpColVector &qdot2) const
{
  checkJointVector(e2, "e2", "vpServoProximity::secondaryTask");
  checkJointVector(de2dt, "de2/dt", "vpServoProximity::secondaryTask");
  const vpProximity::VecQ y = mapQ(de2dt) - m_lambdaValue * mapQ(e2);  // fixed maximum size: no heap
  const vpProximity::VecQ x = m_joint.P.lazyProduct(y);                 // -lambda P e2 + P de2/dt
  writeQ(x, qdot2);
}

void vpServoProximity::computeJointLimitAvoidance(const vpColVector &q, const vpColVector &dq,
                                                  const vpColVector &qmin, const vpColVector &qmax, vpColVector &qdot2,
                                                  double rho, double rho1, double lambda_tune) const
{
  const char *where = "vpServoProximity::secondaryTaskJointLimitAvoidance";
  checkJointVector(q, "q", where);
  checkJointVector(dq, "dq", where);
  checkJointVector(qmin, "qmin", where);
  checkJointVector(qmax, "qmax", where);
  if (!(rho > 0.0 && rho <= 0.5) || !(rho1 > 0.0 && rho1 <= 1.0) || !(lambda_tune >= 0.0) || !std::isfinite(lambda_tune)) {
    std::ostringstream os;
    os << where << ": rho = " << rho << " must be in ]0, 0.5], rho1 = " << rho1 << " in ]0, 1], lambda_tune = " << lambda_tune
       << " finite and >= 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  const int n = m_joint.n;
  for (int i = 0; i < n; ++i)
    if (!(qmax[i] > qmin[i]) || !std::isfinite(q[i]) || !std::isfinite(dq[i])) {
      std::ostringstream os;
      os << where << ": joint " << i << ": q = " << q[i] << ", dq = " << dq[i] << ", [qmin, qmax] = [" << qmin[i] << ", "
         << qmax[i] << "]: q and dq must be finite and qmax > qmin";
      throw vpProximityException(vpProximityException::badParameter, os.str());
    }
  vpProximity::VecQ out = vpProximity::VecQ::Zero(n);
  for (int i = 0; i < n; ++i) {
    const double range = qmax[i] - qmin[i];
    const double l0min = qmin[i] + rho * range, l0max = qmax[i] - rho * range;  // activation thresholds
    const double l1min = l0min - rho * rho1 * range, l1max = l0max + rho * rho1 * range;  // full gain beyond
    double g = 0.0;
    if (q[i] < l0min)
      g = -1.0;
    else if (q[i] > l0max)
      g = 1.0;
    else
      continue;
    const double Pii = m_joint.P(i, i);  // (P g e_i)_i = g P_ii
    if (!(Pii > 0.0))
      continue;  // the task uses joint i fully: nothing left to project
    const double b = std::fabs(dq[i]) / Pii;
    if (!(b < 1.0))
      continue;  // as vpServo: a large ratio does not activate the avoidance of this joint
    double k = 1.0;
    if (q[i] >= l1min && q[i] <= l1max) {
      // between q_l0 and q_l1: the smooth activation of Marey & Chaumette (sigmoid from 0 to 1)
      const double l0 = g > 0.0 ? l0max : l0min, l1 = g > 0.0 ? l1max : l1min;
      k = 1.0 / (1.0 + std::exp(-12.0 * (q[i] - l0) / (l1 - l0) + 6.0));
    }
    out.noalias() -= (k * (1.0 + lambda_tune) * b * g) * m_joint.P.col(i);
  }
  writeQ(out, qdot2);
}

vpServoProximity::JointSaturation vpServoProximity::computeJointLimitSaturation(
  const vpColVector &q, const vpColVector &qdotDesired, const vpColVector &qmin, const vpColVector &qmax,
  const vpColVector &qdotMax, double period, vpColVector &qdot) const
{
  const char *where = "vpServoProximity::computeJointLimitSaturation";
  checkJointVector(q, "q", where);
  checkJointVector(qdotDesired, "qdotDesired", where);
  checkJointVector(qmin, "qmin", where);
  checkJointVector(qmax, "qmax", where);
  checkJointVector(qdotMax, "qdotMax", where);
  if (!(std::isfinite(period) && period > 0.0)) {
    std::ostringstream os;
    os << where << ": period = " << period << " s, must be finite and > 0";
    throw vpProximityException(vpProximityException::badParameter, os.str());
  }
  const int n = m_joint.n;
  vpProximity::VecQ lo(n), hi(n), qd(n);
  for (int i = 0; i < n; ++i) {
    const unsigned u = static_cast<unsigned>(i);
    if (!std::isfinite(q[u]) || !std::isfinite(qdotDesired[u]) || !std::isfinite(qmin[u]) || !std::isfinite(qmax[u]) ||
        !(qmax[u] > qmin[u]) || !std::isfinite(qdotMax[u]) || !(qdotMax[u] > 0.0)) {
      std::ostringstream os;
      os << where << ": joint " << i << ": q = " << q[u] << ", qdotDesired = " << qdotDesired[u] << ", [qmin, qmax] = ["
         << qmin[u] << ", " << qmax[u] << "], qdotMax = " << qdotMax[u]
         << ": every value must be finite, qmax > qmin and qdotMax > 0";
      throw vpProximityException(vpProximityException::badParameter, os.str());
    }
    lo(i) = std::max((qmin[u] - q[u]) / period, -qdotMax[u]);
    hi(i) = std::min((qmax[u] - q[u]) / period, qdotMax[u]);
    if (lo(i) > hi(i)) {  // beyond a limit by more than qdotMax T: back toward it at qdotMax
      const double back = q[u] > qmax[u] ? -qdotMax[u] : qdotMax[u];
      lo(i) = hi(i) = back;
    }
    qd(i) = qdotDesired[u];
  }
  const Joint &j = m_joint;
  JointSaturation out;
  bool held[vpProximity::kMaxJoints];
  vpProximity::VecQ result(n);
  // 1. The whole twist of F_E, W qdot = W qdot_d: the task and the motion it leaves free (along the
  //    plane, about its normal) both kept, when the free joints still span the six directions.
  double s = saturateInNullSpace<6>(j.W, qd, lo, hi, result, held);
  if (s >= 1.0) {
    out.twistPreserved = true;
  } else {
    // 2. The task alone, J qdot = J qdot_d; then, when not even s = 0 holds because of the command's
    //    part in the null space of J (a secondary task, the new law's own), without that part: the
    //    task's minimum-norm joint velocity J^+ J qdot_d (the lower priority gives way first).
    s = saturateInNullSpace<3>(j.J, qd, lo, hi, result, held);
    if (s < 0.0) {
      const vpProximity::VecQ qMin = j.Jplus.lazyProduct(j.J.lazyProduct(qd));
      s = saturateInNullSpace<3>(j.J, qMin, lo, hi, result, held);
      out.nullSpaceDropped = true;
    }
  }
  if (s < 0.0) {  // a joint beyond its limit, brought back at qdotMax: no task velocity kept; clamped
    out.clamped = true;
    s = 0.0;
    for (int i = 0; i < n; ++i) {
      result(i) = std::min(std::max(qd(i), lo(i)), hi(i));
      held[i] = result(i) != qd(i);
    }
  }
  out.taskScale = s;
  for (int i = 0; i < n; ++i)
    if (held[i]) ++out.saturated;
  writeQ(result, qdot);
  return out;
}

vpColVector vpServoProximity::secondaryTaskJointLimitAvoidance(const vpColVector &q, const vpColVector &dq,
                                                               const vpColVector &qmin, const vpColVector &qmax,
                                                               double rho, double rho1, double lambda_tune) const
{
  vpColVector out(q.size());
  computeJointLimitAvoidance(q, dq, qmin, qmax, out, rho, rho1, lambda_tune);
  return out;
}

vpMatrix vpServoProximity::getTaskJacobian() const { return toVp(m_joint.J); }
vpMatrix vpServoProximity::getTaskJacobianInverse() const { return toVp(m_joint.Jinv); }
vpMatrix vpServoProximity::getI_WpW() const { return toVp(m_joint.P); }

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
