// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseScene.h
  \brief The physical set-up of the case study derived from a validated configuration: the Panda
  model, the robot settings, the array mount, the target board, the sensors' settings, the
  desired pose and the initial joint configuration (inverse kinematics of the initial pose), built
  with the simulator's public pieces (vpPandaPaperScene, vpSimBoard, vpPandaModel::inverseKinematics)
  from the configured numbers.
*/
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

#include <casestudy/vpCaseConfig.h>

class vpCaseScene
{
public:
  /*! With \p withRobot (the Panda plant): loads the model file and solves the inverse kinematics
      of the initial pose; without (the kinematic plant, predictions) the scene is only frames.
      \throw vpConfigError when the model file cannot be loaded or the initial pose is not
      reachable (inverse kinematics fails or leaves the joint limits), naming the keys. */
  explicit vpCaseScene(const vpCaseConfig &cfg, bool withRobot = true);
  /*! With the Panda model \p model already loaded (loadModel(), shared by every scene of an
      invocation: the model file is read and validated once), or without a robot when \p model is
      null. \throw vpConfigError when the initial pose is not reachable, naming the keys. */
  vpCaseScene(const vpCaseConfig &cfg, std::shared_ptr<const vpPandaModel> model);

  /*! The Panda model of robot.model_file (relative: to the package root).
      \throw vpConfigError naming the key and the file when it cannot be loaded. */
  static std::shared_ptr<const vpPandaModel> loadModel(const vpCaseConfig &cfg);

  /*! The servo library's array from a configured array and a set of (true or estimated) extrinsics. */
  static vpProximityArray makeArray(const vpCaseArrayConfig &array, const std::vector<vpCaseSensorExtrinsics> &ext);
  /*! The true array \p arrayName of \p cfg (\p caseId = 0), or its estimated model under case
      \p caseId. \throw vpConfigError naming the keys when the servo library refuses the array
      (e.g. every sensor ray in one plane: L_e of rank < 3 at every pose). */
  static vpProximityArray makeArray(const vpCaseConfig &cfg, const std::string &arrayName, int caseId = 0);

  bool hasRobot() const { return m_model != nullptr; }
  const vpPandaModel &model() const { return *m_model; }  //!< only when hasRobot()
  const std::shared_ptr<const vpPandaModel> &sharedModel() const { return m_model; }  //!< null without a robot
  const vpRobotPandaSimParams &robotParams() const { return m_robotParams; }
  const vpSimProximitySensorsParams &sensorParams() const { return m_sensorParams; }
  const vpHomogeneousMatrix &flMe() const { return m_flMe; }
  const vpHomogeneousMatrix &fMt() const { return m_fMt; }   //!< board frame, plane z = 0, +z toward the robot
  double targetWidth() const { return m_width; }
  double targetHeight() const { return m_height; }
  const vpHomogeneousMatrix &fMe_desired() const { return m_fMe_desired; }
  const vpHomogeneousMatrix &fMe_initial() const { return m_fMe_initial; }
  const vpColVector &initialJoints() const { return m_q0; }  //!< only when hasRobot()

private:
  std::shared_ptr<const vpPandaModel> m_model;
  vpRobotPandaSimParams m_robotParams;
  vpSimProximitySensorsParams m_sensorParams;
  vpHomogeneousMatrix m_flMe, m_fMt, m_fMe_desired, m_fMe_initial;
  double m_width{0.0}, m_height{0.0};
  vpColVector m_q0;
};
