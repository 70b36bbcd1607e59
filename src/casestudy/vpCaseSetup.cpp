// SPDX-License-Identifier: GPL-2.0-or-later
// The set-up of case-study runs, built once and shared: see vpCaseSetup.h.
#include <casestudy/vpCaseSetup.h>

#include <cmath>
#include <stdexcept>

#include <casestudy/vpCaseRunner.h>

namespace
{
std::shared_ptr<const vpCaseConfig> notNull(std::shared_ptr<const vpCaseConfig> cfg)
{
  if (!cfg) throw std::invalid_argument("vpCaseSetup: null configuration");
  return cfg;
}
}  // namespace

std::shared_ptr<const vpCaseScene> vpCaseSetup::makeScene(const vpCaseConfig &cfg, vpCasePlantKind plant,
                                                          std::shared_ptr<const vpPandaModel> model)
{
  if (plant != vpCasePlantKind::bullet) return std::make_shared<const vpCaseScene>(cfg, false);
  if (!model) model = vpCaseScene::loadModel(cfg);
  return std::make_shared<const vpCaseScene>(cfg, std::move(model));
}

vpCaseSetup::vpCaseSetup(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, vpCaseLaw law,
                         vpCasePlantKind plant)
  : vpCaseSetup(std::make_shared<const vpCaseConfig>(cfg), caseId, arrayName, law, plant)
{
}

vpCaseSetup::vpCaseSetup(const vpCaseConfig &cfg, const vpRunSpec &spec)
  : vpCaseSetup(cfg, spec.caseId, spec.array, spec.law, spec.plant)
{
}

// The arrays first, then the scene: a configuration with several faults reports the same one as
// the runner always did (an unknown array, an unknown case, a refused array, then the scene).
vpCaseSetup::vpCaseSetup(std::shared_ptr<const vpCaseConfig> cfgIn, int caseId, const std::string &arrayName, vpCaseLaw law,
                         vpCasePlantKind plant, std::shared_ptr<const vpCaseScene> scene)
  : m_cfg(notNull(std::move(cfgIn))), m_caseId(caseId), m_arrayName(arrayName), m_law(law), m_plant(plant),
    m_trueArray(vpCaseScene::makeArray(*m_cfg, arrayName)), m_estArray(vpCaseScene::makeArray(*m_cfg, arrayName, caseId)),
    m_scene(scene ? std::move(scene) : makeScene(*m_cfg, plant))
{
  const vpCaseConfig &cfg = *m_cfg;
  if (plant == vpCasePlantKind::bullet && !m_scene->hasRobot())
    throw std::invalid_argument("vpCaseSetup: the bullet plant needs a scene with the robot (vpCaseSetup::makeScene)");
  m_caseDef = &cfg.caseById(caseId);
  m_theta = m_caseDef->normal_error_deg * M_PI / 180.0;  // n^_T = R_z(theta) n_T (Section IV-B)
  m_deltaStar = m_trueArray.desiredReadings(cfg.desired_distance_m);
  m_fNormal.resize(3);
  for (unsigned int r = 0; r < 3; ++r) m_fNormal[r] = m_scene->fMt()[r][2];
  m_nDesired = m_scene->fMe_desired().getRotationMatrix().t() * m_fNormal;
  m_tMf = m_scene->fMt().inverse();

  m_servoLaw = law == vpCaseLaw::classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                           : vpServoProximity::NEW_GENERALIZED_INVERSE;
  m_interaction = cfg.control.interaction == vpCaseInteraction::desired ? vpServoProximity::DESIRED : vpServoProximity::CURRENT;
  m_jointSpace = cfg.control.command == vpCaseCommand::joint_velocities;
  m_physicsPerControl = static_cast<int>(std::lround(cfg.control.period_s / cfg.robot.physics_dt_s));
  m_controlSteps = static_cast<int>(std::floor(cfg.control.duration_s / cfg.control.period_s + 1e-9)) + 1;
}

bool vpCaseSetup::matches(const vpRunSpec &spec) const
{
  return spec.caseId == m_caseId && spec.array == m_arrayName && spec.law == m_law && spec.plant == m_plant;
}
