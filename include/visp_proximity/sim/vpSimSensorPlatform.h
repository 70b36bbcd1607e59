// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimSensorPlatform.h
  \brief What a simulated proximity array is mounted on: the simulated time, the pose of the
  array's frame F_E in the world frame F_0, and ray casts against the world.
*/
#pragma once

#include <optional>

#include <visp3/core/vpHomogeneousMatrix.h>

/*! The frame of the platform a proximity array is fixed on: its sensors' origins and axes are
    given in that frame (vpSimProximitySensorsParams::mount).
    - EndEffector: F_E (vpRobot::END_EFFECTOR_FRAME), the case study's mount (F_E is the array);
    - Tool: the tool / camera frame F_C fixed on F_E by eMc (vpRobot::TOOL_FRAME, set_eMc), the
      mount of a program also written for vpRobotFranka, where the array is the tool;
    - Flange: the flange frame (F_E is fixed on it by flMe). */
enum class vpSimMountFrame { EndEffector, Tool, Flange };

/*!
  \class vpSimSensorPlatform
  \brief Interface that vpSimProximitySensors samples: the Bullet Panda (vpRobotPandaSim) and the
  ideal velocity-resolved end effector (vpSimKinematicEndEffector) both implement it, so the same
  sensor model (noise, sampling period, latency) runs on either.
*/
class vpSimSensorPlatform
{
public:
  virtual ~vpSimSensorPlatform() = default;
  /*! Simulated time (s). */
  virtual double getTime() const = 0;
  /*! Pose of F_E in F_0, written into \p fMe (no allocation). */
  virtual void get_fMe(vpHomogeneousMatrix &fMe) const = 0;
  /*! Pose of the mount frame \p frame in F_0, written into \p fMx. The default is for a platform
      whose tool and flange frames are F_E itself (vpSimKinematicEndEffector): get_fMe for all
      three; vpRobotPandaSim overrides it with its flMe and eMc. */
  virtual void getMountPose(vpSimMountFrame frame, vpHomogeneousMatrix &fMx) const
  {
    (void)frame;
    get_fMe(fMx);
  }
  /*! True when there is something a sensor ray can see. */
  virtual bool hasTarget() const = 0;
  /*! Closest hit of the ray fOrigin + s fDir, s in [0, length], against what sensor rays see
      (the target board: never the robot). \p fOrigin, \p fDir (unit) in F_0. \return s (m). */
  virtual std::optional<double> castSensorRay(const double *fOrigin, const double *fDir, double length) const = 0;
};
