// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpBenchMujoco.h
  \brief The peer baseline of issue 20: the same Panda scene in MuJoCo (2.2.2, Debian's
  libmujoco-dev), for the benchmarks and their equality checks only.

  vpBenchMujocoMjcf() writes an MJCF from a vpPandaModel (data/panda.yaml): one body per link whose
  frame is the link's modified-DH frame F_i (so MuJoCo's body poses are vpPandaModel's frames), the
  same masses, centres of mass and inertia tensors, the same capsules (none of them colliding: the
  simulator has no arm-board contact and no self-collision by default), one hinge per joint with
  the Panda's position limits, one `velocity` actuator per joint with forcerange = +-tau_max, the
  board as a thin box whose face is the board's plane, and one `rangefinder` per sensor of the
  array at the sensor's origin, its z axis along the sensor's axis. vpBenchMujoco loads it (from
  memory) and steps it. MuJoCo stays in the .cpp.
*/
#pragma once

#include <array>
#include <memory>
#include <string>

#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpSceneSnapshot.h>

/*! The MuJoCo settings of the baseline: those a MuJoCo user would pick to track joint velocities
    at 1 kHz (docs/benchmarks.md, "The peer: MuJoCo"). */
struct vpBenchMujocoSettings {
  double dt{1e-3};                //!< option timestep (s)
  std::array<double, 7> kv{};     //!< velocity actuator gains (N m s/rad)
  bool implicitIntegrator{true};  //!< option integrator: implicit (true) or Euler
  /*! qfrc_applied = qfrc_bias (gravity and Coriolis) at every step, as the Panda's own controller
      compensates gravity under its velocity interface; the actuators then only track. */
  bool biasCompensation{true};
  double gravity{9.81};  //!< m/s^2 along -z

  /*! The baseline's settings: kv_i = tau_max_i / (0.1 rad/s), i.e. the actuator spends the
      joint's whole torque range on a 0.1 rad/s velocity error (870 and 120 N m s/rad), implicit
      integrator (Euler is unstable with these gains on the wrist joints: kv dt / I > 2),
      bias compensation on. */
  static vpBenchMujocoSettings userDefaults(const vpPandaModel &model);
};

/*! The board: |x| <= width/2, |y| <= height/2 of the plane z = 0 of F_T, face +z_T. */
struct vpBenchMujocoBoard {
  vpHomogeneousMatrix fMt;
  double width{0.0}, height{0.0};
};

/*! The MJCF text. \p array and \p board may be null (then no rangefinders / no board). The array's
    frame F_E is the flange frame times \p flMe. */
std::string vpBenchMujocoMjcf(const vpPandaModel &model, const vpBenchMujocoSettings &settings, const vpHomogeneousMatrix &flMe,
                              const vpProximityArray *array, const vpBenchMujocoBoard *board);

/*!
  \class vpBenchMujoco
  \brief The MuJoCo model and data of vpBenchMujocoMjcf(), stepped at settings.dt.

  One physics step is beginStep() (mj_step1: poses and rangefinders of the current state, then the
  bias compensation), the caller's velocity targets, endStep() (mj_step2: actuation, constraints,
  integration); step() does both with the targets last set.
*/
class vpBenchMujoco
{
public:
  /*! \throw std::runtime_error with MuJoCo's message when the model does not compile. */
  vpBenchMujoco(const vpPandaModel &model, const vpBenchMujocoSettings &settings, const vpHomogeneousMatrix &flMe,
                const vpProximityArray *array = nullptr, const vpBenchMujocoBoard *board = nullptr);
  ~vpBenchMujoco();
  vpBenchMujoco(const vpBenchMujoco &) = delete;
  vpBenchMujoco &operator=(const vpBenchMujoco &) = delete;

  const std::string &mjcf() const;
  /*! Teleports to \p q (7, rad) at rest, time 0, and computes the poses and sensors there (mj_forward). */
  void setPosition(const double *q);
  /*! Velocity targets (7, rad/s) of the actuators (ctrl), kept until changed. */
  void setVelocityTargets(const double *qdot);
  void beginStep();
  void endStep();
  void step()
  {
    beginStep();
    endStep();
  }
  void getJoints(double *q, double *qdot) const;
  double time() const;

  /*! Pose in F_0 of frame \p i as MuJoCo computed it at the last beginStep / setPosition:
      1..7 the link (DH) frames, 8 the flange, 9 the array frame F_E. */
  vpHomogeneousMatrix framePose(int i) const;
  void get_fMe(vpHomogeneousMatrix &fMe) const;
  unsigned int sensorCount() const;
  /*! Rangefinder \p i (m) at the last beginStep / setPosition, -1 when its ray meets nothing. */
  double range(unsigned int i) const;
  /*! Distance (m) along the ray \p fOrigin + s \p fDir (F_0, \p fDir unit) to the board (mj_ray
      restricted to the board's geom group), -1 when it misses, as of the last beginStep / setPosition. */
  double castBoardRay(const double *fOrigin, const double *fDir) const;
  /*! The capsules of the arm and of the array's body in F_0 from MuJoCo's geom poses (the runner's
      collision check), time; rays and board untouched. */
  void fillCapsules(vpSceneSnapshot &snap) const;

private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};
