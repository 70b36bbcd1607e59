// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimKinematicEndEffector.h
  \brief An ideal velocity-resolved end effector in front of the target board: the plant that
  separates what a control law does from what a robot arm does.
*/
#pragma once

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/sim/vpSceneSnapshot.h>
#include <visp_proximity/sim/vpSimBoard.h>
#include <visp_proximity/sim/vpSimSensorPlatform.h>

/*!
  \class vpSimKinematicEndEffector
  \brief The frame F_E of the proximity array moved exactly by the commanded twist, with no arm:
  at each step of dt, fMe <- fMe exp(v dt), v = (v, omega) of F_E expressed in F_E held constant
  over the step (vpExponentialMap::direct: the exact SE(3) exponential, so a twist held over a
  control period of n steps moves F_E by exp(v n dt) up to rounding). The target board is the
  rectangle |x| <= width/2, |y| <= height/2 of the plane z = 0 of F_T, as vpRobotPandaSim::setTarget;
  a sensor ray is intersected with it analytically (both faces, as Bullet's triangle mesh).

  No joints, no joint limits, no singularities, no saturation, no dynamics. The array's body (the
  capsules of vpRobotPandaSim's link 8, from the flange frame \p flMe back from F_E) is given by
  fillSnapshot(), so that a caller can refuse a motion through the board.
*/
class vpSimKinematicEndEffector : public vpSimSensorPlatform
{
public:
  /*! \p dt: step (s), finite and > 0. \throw vpSimException::badParameter. */
  explicit vpSimKinematicEndEffector(double dt);

  /*! Places F_E at \p fMe (time unchanged, velocity reset to zero). */
  void setPosition(const vpHomogeneousMatrix &fMe);
  /*! The flange frame relative to F_E's mount (drawing and the body's mount capsule only). */
  void set_flMe(const vpHomogeneousMatrix &flMe);
  /*! The board, as vpRobotPandaSim::setTarget. \throw vpSimException::badParameter on a size not
      finite and > 0. */
  void setTarget(const vpHomogeneousMatrix &fMt, double width, double height);
  /*! Same with the board's geometry. \throw vpSimException::badParameter on an empty board. */
  void setTarget(const vpSimBoard &board);
  /*! Twist (v, omega) of F_E in F_E (m/s, rad/s), 6 finite values, held until the next call.
      \throw vpSimException::badDimension / badParameter. */
  void setVelocity(const vpColVector &v);
  /*! One step of dt with the held twist. */
  void step();

  double getTime() const override { return m_time; }
  void get_fMe(vpHomogeneousMatrix &fMe) const override { fMe = m_fMe; }
  bool hasTarget() const override { return m_hasTarget; }
  std::optional<double> castSensorRay(const double *fOrigin, const double *fDir, double length) const override;

  /*! Time, fMe, the array's body capsules (link 8), the board's corners; rays cleared. */
  void fillSnapshot(vpSceneSnapshot &snap) const;

private:
  double m_dt;
  double m_time{0.0};
  vpHomogeneousMatrix m_fMe, m_eMfl, m_fMt, m_tMf, m_stepM;
  double m_w{0.0}, m_h{0.0};
  bool m_hasTarget{false};
};
