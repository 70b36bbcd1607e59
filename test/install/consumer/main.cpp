// SPDX-License-Identifier: GPL-2.0-or-later
// A user's servo step with the installed library: the paper's redundant array, perfect model;
// then the simulated Panda used as a ViSP robot through vpRobot * (issue 17), checked against
// vpPandaModel, with the installed model file found by vpPandaModel::loadDefault().
#include <cmath>
#include <iostream>
#include <memory>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpPoseVector.h>
#include <visp3/robot/vpRobot.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>

int main()
{
  const vpProximityArray array = vpProximityArray::paperRedundant();
  vpServoProximity task(array);
  task.setLambda(0.8);
  task.setDesiredDistance(0.20);
  // Plane 30 cm away, tilted 10 deg about z of F_E.
  const double t = 10.0 * M_PI / 180.0;
  vpPlane ePlane(-std::sin(t), std::cos(t), 0.0, 0.30);
  const vpColVector delta = array.measure(ePlane);
  vpColVector n_T(3);
  n_T[0] = ePlane.getA(); n_T[1] = ePlane.getB(); n_T[2] = ePlane.getC();
  vpColVector v(6);
  task.computeControlLaw(delta, n_T, v);
  // The task must decrease as e_dot = -lambda e: L_e v = -lambda e.
  const vpColVector edot = task.getInteractionMatrix() * v;
  const vpColVector e = task.getError();
  double err = 0.0;
  for (unsigned i = 0; i < 3; ++i) err = std::max(err, std::fabs(edot[i] + 0.8 * e[i]));
  // The simulator: the installed model file, a Bullet world, 100 physics steps at rest.
  const vpPandaModel panda = vpPandaModel::load(PANDA_MODEL);
  vpRobotPandaSim robot(panda);
  robot.setSamplingTime(0.0);  // stepped by hand below
  robot.setPosition(vpPandaModel::getQNeutral());
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);  // as every ViSP robot, before setVelocity()
  robot.setVelocity(vpRobot::JOINT_STATE, vpColVector(vpPandaModel::kDof, 0.0));
  robot.step(100);
  vpColVector q;
  robot.getPosition(vpRobot::JOINT_STATE, q);
  const double drift = (q - vpPandaModel::getQNeutral()).frobeniusNorm();
  std::cout << "v = " << v.t() << "\n|L v + lambda e| = " << err << "\n"
            << "simulated time " << robot.getTime() << " s, joint drift at rest " << drift << " rad\n";
  if (err > 1e-9 || q.size() != vpPandaModel::kDof || !(drift < 1e-3)) return 1;

  // The simulator as a vpRobot: the model file the package installed, found without a macro.
  if (vpPandaModel::defaultModelFile() != PANDA_MODEL) {
    std::cout << "loadDefault reads " << vpPandaModel::defaultModelFile() << ", expected " << PANDA_MODEL << "\n";
    return 1;
  }
  vpRobot *r = new vpRobotPandaSim(vpPandaModel::loadDefault());
  const std::unique_ptr<vpRobot> owner(r);
  vpRobotPandaSim &sim = dynamic_cast<vpRobotPandaSim &>(*r);
  const vpPandaPaperScene scene;  // the paper's mount, board and initial pose
  scene.setUp(sim);
  sim.setSamplingTime(0.01);      // each setVelocity(): 10 physics steps of 1 ms
  r->setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpPoseVector fPe0;
  sim.getPosition(vpRobot::END_EFFECTOR_FRAME, fPe0);
  vpColVector ve(6);
  ve[0] = 0.02; ve[1] = -0.01; ve[2] = 0.01; ve[3] = 0.05; ve[5] = -0.05;
  for (int k = 0; k < 50; ++k) r->setVelocity(vpRobot::END_EFFECTOR_FRAME, ve);  // 0.5 s
  vpMatrix eJe;
  r->get_eJe(eJe);
  r->getPosition(vpRobot::JOINT_STATE, q);
  vpPoseVector fPe;
  sim.getPosition(vpRobot::END_EFFECTOR_FRAME, fPe);
  const vpMatrix eJeModel = panda.get_eJe(q, scene.get_flMe());
  const vpHomogeneousMatrix fMeModel = panda.get_fMflange(q) * scene.get_flMe();
  double dJ = 0.0, dM = 0.0, dMove = 0.0;
  for (unsigned i = 0; i < 6; ++i)
    for (unsigned j = 0; j < 7; ++j) dJ = std::max(dJ, std::fabs(eJe[i][j] - eJeModel[i][j]));
  // The twist held in F_E for 0.5 s moves F_E by exp(0.5 ve) (up to the velocity tracking).
  const vpHomogeneousMatrix fMe(fPe), moved = vpHomogeneousMatrix(fPe0) * vpExponentialMap::direct(ve, 0.5);
  for (unsigned i = 0; i < 3; ++i)
    for (unsigned j = 0; j < 4; ++j) {
      dM = std::max(dM, std::fabs(fMe[i][j] - fMeModel[i][j]));
      dMove = std::max(dMove, std::fabs(fMe[i][j] - moved[i][j]));
    }
  std::cout << "vpRobot *: " << sim.getTime() << " s simulated, |eJe - model| = " << dJ << ", |fMe - model FK| = " << dM
            << ", |fMe - fMe0 exp(0.5 v)| = " << dMove << "\n";
  if (dJ != 0.0 || dM > 1e-12 || dMove > 1e-3 || std::fabs(sim.getTime() - 0.5) > 1e-12) return 1;
  std::cout << "consumer: ok" << std::endl;
  return 0;
}
