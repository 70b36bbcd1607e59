// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpCaseSetup.h
  \brief What a configuration, a case, an array, a law and a plant determine before any run: the
  true and estimated arrays, the scene (for the Panda: its model and the inverse kinematics of the
  initial pose), delta*, the board's normal, n*_T, theta and the settings translated for the servo
  library. Built once, then const, and shared by the validation, the prediction (vpPredictCase)
  and every run (vpClosedLoop, the per-run state over it).
*/
#pragma once

#include <memory>
#include <string>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePlant.h>
#include <casestudy/vpCaseScene.h>

struct vpRunSpec;

/*!
  \class vpCaseSetup
  \brief The immutable description one run, or many, of case caseId(), array arrayName(), law law()
  on plant plant() is built on (Section IV of Thomas & Chaumette, RA-L 2023).

  \code
  const auto cfg = std::make_shared<const vpCaseConfig>(loadCaseConfig("config/paper.yaml"));
  const auto scene = vpCaseSetup::makeScene(*cfg, vpCasePlantKind::bullet);   // the model read once, one IK
  const vpCaseSetup setup(cfg, 4, "minimal", vpCaseLaw::classical, vpCasePlantKind::bullet, scene);
  const vpCasePrediction p = vpPredictCase(setup);   // no simulation
  vpClosedLoop loop(setup, spec);                    // a run: the per-run state over the set-up
  \endcode

  The scene depends on the configuration and the plant only, so the set-ups of one configuration
  may share one (makeScene()); a set-up keeps its configuration and its scene alive.
*/
class vpCaseSetup
{
public:
  /*! Builds the arrays (true, then estimated under \p caseId), then the scene of \p plant (bullet:
      the model file loaded and the inverse kinematics solved) from a copy of \p cfg.
      \throw vpConfigError for an unknown case or array, an array the servo library refuses, a
      model file that cannot be loaded or an initial pose that is not reachable, naming the keys. */
  vpCaseSetup(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, vpCaseLaw law, vpCasePlantKind plant);
  /*! The same on the shared configuration \p cfg (not null) and, when \p scene is not null, on that
      scene (makeScene() of the same configuration: for bullet it must have the robot,
      std::invalid_argument otherwise); a null \p scene is built here. */
  vpCaseSetup(std::shared_ptr<const vpCaseConfig> cfg, int caseId, const std::string &arrayName, vpCaseLaw law,
              vpCasePlantKind plant, std::shared_ptr<const vpCaseScene> scene = {});
  /*! The set-up of \p spec's case, array, law and plant on a copy of \p cfg. */
  vpCaseSetup(const vpCaseConfig &cfg, const vpRunSpec &spec);

  /*! The scene of \p cfg for \p plant: with the Panda (\p model, or robot.model_file loaded when
      \p model is null, and the inverse kinematics of the initial pose) for bullet, frames only for
      kinematic. \throw vpConfigError as vpCaseScene. */
  static std::shared_ptr<const vpCaseScene> makeScene(const vpCaseConfig &cfg, vpCasePlantKind plant,
                                                      std::shared_ptr<const vpPandaModel> model = {});

  const vpCaseConfig &config() const { return *m_cfg; }
  const std::shared_ptr<const vpCaseConfig> &sharedConfig() const { return m_cfg; }
  int caseId() const { return m_caseId; }
  const std::string &arrayName() const { return m_arrayName; }
  vpCaseLaw law() const { return m_law; }
  vpCasePlantKind plant() const { return m_plant; }
  /*! True when \p spec names this set-up's case, array, law and plant. */
  bool matches(const vpRunSpec &spec) const;

  const vpCaseDefinition &caseDefinition() const { return *m_caseDef; }
  const vpProximityArray &trueArray() const { return m_trueArray; }       //!< the true extrinsics
  const vpProximityArray &estimatedArray() const { return m_estArray; }   //!< the case's estimated model (Tables II, III)
  const vpCaseScene &scene() const { return *m_scene; }
  const std::shared_ptr<const vpCaseScene> &sharedScene() const { return m_scene; }

  const vpColVector &desiredReadings() const { return m_deltaStar; }  //!< delta* at desired.distance_m (N, m)
  const vpColVector &boardNormal() const { return m_fNormal; }        //!< n_0: the board's unit normal in F_0 (+z of F_T)
  const vpColVector &desiredNormal() const { return m_nDesired; }     //!< n*_T: the true normal in F_E at the desired pose
  double normalError() const { return m_theta; }                      //!< theta (rad): n^_T = R_z(theta) n_T (Section IV-B)
  const vpHomogeneousMatrix &tMf() const { return m_tMf; }            //!< F_0 in the board's frame

  vpServoProximity::vpControlLaw servoLaw() const { return m_servoLaw; }             //!< eq. (12) or (20)
  vpServoProximity::vpInteractionAt interactionAt() const { return m_interaction; }  //!< control.interaction
  bool jointSpace() const { return m_jointSpace; }  //!< control.command: joint_velocities
  int physicsStepsPerControl() const { return m_physicsPerControl; }  //!< control.period_s / robot.physics_dt_s
  int controlSteps() const { return m_controlSteps; }  //!< rows of a run that is not stopped: floor(duration / T) + 1

private:
  std::shared_ptr<const vpCaseConfig> m_cfg;
  int m_caseId{0};
  std::string m_arrayName;
  vpCaseLaw m_law{vpCaseLaw::classical};
  vpCasePlantKind m_plant{vpCasePlantKind::bullet};
  const vpCaseDefinition *m_caseDef{nullptr};
  vpProximityArray m_trueArray, m_estArray;
  std::shared_ptr<const vpCaseScene> m_scene;
  vpColVector m_deltaStar, m_fNormal, m_nDesired;
  double m_theta{0.0};
  vpHomogeneousMatrix m_tMf;
  vpServoProximity::vpControlLaw m_servoLaw{vpServoProximity::CLASSICAL_PSEUDO_INVERSE};
  vpServoProximity::vpInteractionAt m_interaction{vpServoProximity::CURRENT};
  bool m_jointSpace{false};
  int m_physicsPerControl{0}, m_controlSteps{0};
};
