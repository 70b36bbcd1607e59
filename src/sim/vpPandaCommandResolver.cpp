// SPDX-License-Identifier: GPL-2.0-or-later
// The simulated Panda's command resolution, Bullet-free: see vpPandaCommandResolver.h.
#include <visp_proximity/sim/vpPandaCommandResolver.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include <visp_proximity/sim/vpSimException.h>

#include "vpSimLinalg6.h"

namespace
{
using Mat6 = Eigen::Matrix<double, 6, 6>;
}

vpPandaCommandResolver::vpPandaCommandResolver(const vpPandaModel &model, double dt, double singularValueThreshold,
                                               double maxDamping)
  : m_model(model), m_dt(dt), m_threshold(singularValueThreshold), m_maxDamping(maxDamping)
{
}

void vpPandaCommandResolver::set_flMe(const vpHomogeneousMatrix &flMe)
{
  for (unsigned i = 0; i < 3; ++i) {
    for (unsigned j = 0; j < 3; ++j)
      m_flRe(i, j) = flMe[i][j];
    m_flTe(i) = flMe[i][3];
  }
}

void vpPandaCommandResolver::setJointVelocity(const double *qdot)
{
  for (int i = 0; i < 7; ++i)
    m_qdot(i) = qdot[i];
  m_frame = Frame::Joint;
  m_twistScale = 1.0;
  m_lastScale = 1.0;
}

void vpPandaCommandResolver::setTwist(Frame frame, const Vec6 &v, double scale)
{
  m_twist = v;
  m_twistScale = scale;
  m_lastScale = scale;
  m_frame = frame;
}

void vpPandaCommandResolver::stop()
{
  m_frame = Frame::Joint;
  m_qdot.setZero();
  m_twistScale = 1.0;
}

double vpPandaCommandResolver::twistScale(const double *v, double vMax, double wMax)
{
  const Eigen::Map<const Vec6> x(v);
  const double nv = x.head<3>().norm(), nw = x.tail<3>().norm();
  double s = 1.0;
  if (nv > vMax)
    s = std::min(s, vMax / nv);
  if (nw > wMax)
    s = std::min(s, wMax / nw);
  return s;
}

void vpPandaCommandResolver::resolve(const double *q, Vec7 &targets)
{
  const vpPandaModelData &d = m_model.data();
  if (m_frame == Frame::Joint) {
    targets = m_qdot;
  } else {
    m_model.computePoses(q, m_poses);
    const Eigen::Vector3d fPe = m_poses.t[8] + m_poses.R[8] * m_flTe;
    vpPandaModel::computeJacobian(m_poses, fPe, m_J);
    Vec6 fv = m_twist;
    if (m_frame == Frame::EndEffector) {
      const Eigen::Matrix3d fRe = m_poses.R[8] * m_flRe;
      fv.head<3>() = fRe * m_twist.head<3>();
      fv.tail<3>() = fRe * m_twist.tail<3>();
    }
    Mat6 &A = m_lastA;  // kept for getSmallestSingularValue()
    A.noalias() = m_J * m_J.transpose();
    m_converted = true;
    m_sigmaMin.reset();
    // sigma_min^2 = lambda_min(fJe fJe^T). The damping rule needs it only when sigma_min <
    // threshold. If A - (1 + 1e-6) threshold^2 I (minus a rounding allowance) has a Cholesky
    // factorization, it is positive definite, so lambda_min(A) > threshold^2 beyond any rounding
    // of the eigen-solve (~1e-16 ||A||): no damping, exactly as the rule below gives, without
    // the 6x6 eigen-solve (most of the conversion's cost). Otherwise the eigen-solve decides.
    // (Fixed-size root-free Cholesky of vpSimLinalg6.h: Eigen::LLT's test at a fraction of its
    // cost; A = B + c I with c > 0 is then positive definite too, and its factors solve the system.)
    const double t2 = m_threshold * m_threshold;
    const double shift = (1.0 + 1e-6) * t2 + 1e-13 * A.trace();
    Mat6 L;
    Vec6 invD;
    if (vpSimLinalg::ldlt(A, shift, L, invD) && vpSimLinalg::ldlt(A, 0.0, L, invD)) {
      m_nearSingular = false;
      Vec6 x = fv;
      vpSimLinalg::ldltSolve(L, invD, x);
      targets.noalias() = m_J.transpose() * x;
    } else {
      const double lmin = Eigen::SelfAdjointEigenSolver<Mat6>(A, Eigen::EigenvaluesOnly).eigenvalues()(0);
      const double smin = std::sqrt(std::max(0.0, lmin));
      m_sigmaMin = smin;
      double lambda2 = 0.0;
      m_nearSingular = smin < m_threshold;
      if (m_nearSingular) {
        const double r = smin / m_threshold;
        lambda2 = (1.0 - r * r) * m_maxDamping * m_maxDamping;
      }
      Mat6 Ad = A;
      Ad.diagonal().array() += lambda2;
      targets.noalias() = m_J.transpose() * Ad.ldlt().solve(fv);
    }
  }
  // Joint velocity limits: scale the whole vector.
  double s = 1.0;
  for (int i = 0; i < 7; ++i) {
    const double a = std::fabs(targets(i));
    if (a > d.qdotMax[i])
      s = std::min(s, d.qdotMax[i] / a);
  }
  if (!std::isfinite(targets.sum()))
    throw vpSimException(vpSimException::badState, "vpRobotPandaSim: non-finite joint velocity command");
  targets *= s;
  m_lastScale = s * (m_frame == Frame::Joint ? 1.0 : m_twistScale);
  // Joint position limits: block the joint at its limit.
  m_limitReached.reset();
  for (int i = 0; i < 7; ++i) {
    // Largest speed toward the limit from which the joint can stop at it with its maximum
    // deceleration qddot_max (v^2 = 2 a distance), and never more than the distance in one step.
    const double dUp = std::max(0.0, d.qMax[i] - q[i]), dDown = std::max(0.0, q[i] - d.qMin[i]);
    const double hi = std::min(std::sqrt(2.0 * d.qddotMax[i] * dUp), dUp / m_dt);
    const double lo = -std::min(std::sqrt(2.0 * d.qddotMax[i] * dDown), dDown / m_dt);
    if (targets(i) > hi || targets(i) < lo) {
      targets(i) = std::clamp(targets(i), lo, hi);
      if (!m_limitReached)
        m_limitReached = i;
    }
  }
}

std::optional<double> vpPandaCommandResolver::getSmallestSingularValue() const
{
  if (!m_converted)
    return std::nullopt;
  if (!m_sigmaMin) {
    const double lmin = Eigen::SelfAdjointEigenSolver<Mat6>(m_lastA, Eigen::EigenvaluesOnly).eigenvalues()(0);
    m_sigmaMin = std::sqrt(std::max(0.0, lmin));
  }
  return m_sigmaMin;
}
