// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchBareBullet.h
  \brief The baseline of issue 7 part 2: a bare Bullet world holding only the Panda btMultiBody,
  built from the same vpPandaModel as vpRobotPandaSim (same links, inertias in their principal
  frames, zero damping, gyroscopic term), with the same 7 btMultiBodyJointMotor (max impulse
  tau_max dt) and 7 btMultiBodyJointLimitConstraint, the same solver iterations, gravity and
  dt, stepped by stepSimulation(dt, 0, dt). The arm's capsule colliders (needed: see the .cpp) that
  collide with nothing; no target, no command conversion:
  what remains of a simulator step once everything that is not Bullet's dynamics is removed.
  Bullet stays in the .cpp.
*/
#pragma once

#include <memory>

#include <visp_proximity/sim/vpPandaModel.h>

/*! Constraint solver of the bare world: the simulator's (projected Gauss-Seidel,
    btMultiBodyConstraintSolver) or Bullet's direct MLCP solver (btMultiBodyMLCPConstraintSolver
    with btDantzigSolver), measured as a possible replacement. */
enum class vpBareSolver { PGS, MLCP_Dantzig };

class vpBenchBareBullet
{
public:
  /*! \p jointLimits false: no btMultiBodyJointLimitConstraint (to measure what they cost). */
  vpBenchBareBullet(const vpPandaModel &model, int solverIterations, bool jointLimits = true,
                    vpBareSolver solver = vpBareSolver::PGS, double dt = 1e-3, double gravity = 9.81);
  ~vpBenchBareBullet();
  vpBenchBareBullet(const vpBenchBareBullet &) = delete;
  vpBenchBareBullet &operator=(const vpBenchBareBullet &) = delete;

  /*! Teleports to \p q (7, rad) at rest. */
  void setPosition(const double *q);
  /*! Velocity targets (7, rad/s) of the motors, kept until changed. */
  void setVelocityTargets(const double *qdot);
  void step();
  void getJoints(double *q, double *qdot) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};
