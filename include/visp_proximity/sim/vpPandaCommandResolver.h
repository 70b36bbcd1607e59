// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPandaCommandResolver.h
  \brief The low-level control of the simulated Panda without its physics engine: a held velocity
  command turned into the joint velocity targets of the motors, one physics step at a time.
*/
#pragma once

#include <optional>

#include <Eigen/Core>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/sim/vpPandaModel.h>

/*!
  \class vpPandaCommandResolver
  \brief Steps 1-3 of vpRobotPandaSim's low-level control (see its class description), for any
  engine that executes joint velocity targets: vpRobotPandaSim (Bullet) and the benchmarks' MuJoCo
  baseline use this one class, so both resolve a command the same way.

  The command is held until changed: joint velocities, or a twist of F_E in F_E (EndEffector) or in
  F_0 (Reference), already saturated by the caller (twistScale() gives the factor). At each physics
  step, resolve(q) gives the targets at the joints q:
  1. a twist is mapped to F_0 and solved with fJe(q): qdot* = fJe^T (fJe fJe^T + lambda^2 I)^-1 v,
     lambda = 0 unless sigma_min(fJe) < singularValueThreshold, then
     lambda^2 = (1 - (sigma_min / threshold)^2) maxDamping^2 (damped least squares);
  2. qdot* is scaled as a whole so that |qdot*_i| <= qdot_max_i;
  3. each joint's target toward its limit is clamped to min(sqrt(2 qddot_max_i d_i), d_i / dt), d_i
     the distance to the limit (jointLimitReached() then names the first such joint).
  Allocation-free. Not thread-safe.
*/
class vpPandaCommandResolver
{
public:
  using Vec6 = Eigen::Matrix<double, 6, 1>;  //!< a twist (v, omega)
  using Vec7 = Eigen::Matrix<double, 7, 1>;  //!< joint velocities
  /*! The frame of the held command. */
  enum class Frame { Joint, EndEffector, Reference };

  /*! \p model must outlive the resolver; \p dt the physics step (s), \p singularValueThreshold and
      \p maxDamping as vpRobotPandaSimParams (checked by the caller). The command starts at zero
      joint velocity, flMe at identity. */
  vpPandaCommandResolver(const vpPandaModel &model, double dt, double singularValueThreshold, double maxDamping);

  /*! The pose of F_E in the flange frame (rigid, checked by the caller). */
  void set_flMe(const vpHomogeneousMatrix &flMe);
  /*! Holds the joint velocities \p qdot (7, rad/s, finite). */
  void setJointVelocity(const double *qdot);
  /*! Holds the twist \p v (v, omega) of F_E in \p frame (EndEffector or Reference), already scaled
      by \p scale (reported by getCommandScale()). */
  void setTwist(Frame frame, const Vec6 &v, double scale);
  /*! Holds zero joint velocity. */
  void stop();
  /*! Forgets the joint-limit flag of the last step (after a teleport). */
  void clearJointLimit() { m_limitReached.reset(); }

  /*! Factor in (0, 1] that saturates the twist \p v (6) to |v| <= vMax, |omega| <= wMax. */
  static double twistScale(const double *v, double vMax, double wMax);

  /*! Steps 1-3 at the joints \p q (7, rad): the joint velocity targets (rad/s).
      \throw vpSimException::badState when the targets are not finite. */
  void resolve(const double *q, Vec7 &targets);

  /*! Factor (0, 1] applied to the command at the last step (twist saturation times step 2). */
  double getCommandScale() const { return m_lastScale; }
  /*! Index (0..6) of the first joint braked at its limit at the last step, or nullopt. */
  std::optional<int> jointLimitReached() const { return m_limitReached; }
  /*! sigma_min of fJe at the last twist resolution (nullopt before any); computed on demand (a 6x6
      symmetric eigen-solve) when that step could decide the damping without it. */
  std::optional<double> getSmallestSingularValue() const;
  /*! True when the last twist resolution used damping (sigma_min < threshold). */
  bool isNearSingularity() const { return m_nearSingular; }

private:
  const vpPandaModel &m_model;
  double m_dt, m_threshold, m_maxDamping;
  Eigen::Matrix3d m_flRe{Eigen::Matrix3d::Identity()};
  Eigen::Vector3d m_flTe{Eigen::Vector3d::Zero()};
  Frame m_frame{Frame::Joint};
  Vec7 m_qdot{Vec7::Zero()};  // joint command
  Vec6 m_twist{Vec6::Zero()};  // twist command (saturated), in F_E or F_0
  double m_twistScale{1.0}, m_lastScale{1.0};
  std::optional<int> m_limitReached;
  // fJe fJe^T of the last twist resolution, for sigma_min on demand (mutable cache).
  bool m_converted{false};
  Eigen::Matrix<double, 6, 6> m_lastA{Eigen::Matrix<double, 6, 6>::Zero()};
  mutable std::optional<double> m_sigmaMin;
  bool m_nearSingular{false};
  // scratch
  vpPandaPoses m_poses;
  Eigen::Matrix<double, 6, 7> m_J;
};
