// SPDX-License-Identifier: GPL-2.0-or-later
// Getting started with visp_proximity: the code of the README's quick start and of the API
// documentation's main page (included there by \snippet), compiled and run as the ctest
// docs_getting_started and installed as an example (share/visp_proximity/examples).
//   1. the servo library alone: one control step of the paper's new law on a plane in front of the array;
//   2. the simulator: the same law closing the loop on the simulated Panda through vpRobot &,
//      the paper's case I. Exit code 0 when the task error, averaged over the last second (the
//      readings carry 5 mm of noise), ends below 5 mm after the whole 10 s.
#include <cmath>
#include <iostream>

#include <visp3/core/vpPlane.h>
#include <visp3/robot/vpRobot.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

int main()
{
  //! [library]
  vpProximityArray array = vpProximityArray::paperRedundant();    // Table I, C of eq. (9)
  vpServoProximity task(array);                                   // or an estimated array
  task.setLambda(0.8);                                            // or a vpAdaptiveGain
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);  // or CLASSICAL_PSEUDO_INVERSE
  task.setDesiredDistance(0.20);                                  // F_E parallel to the plane, 20 cm along y_E
  vpProximityPlaneEstimator planeFit(array);                      // the plane through the array's hit points
  vpProximityPlaneFit plane;                                      // normal (F_E, toward the sensors), distance, residual

  vpColVector delta = array.measure(vpPlane(-std::sin(0.17), std::cos(0.17), 0.0, 0.30));  // N readings (m): a plane 30 cm away
  vpColVector v(6);
  if (planeFit.estimate(delta, plane) != vpProximityPlaneEstimator::OK)  // NOT_A_HIT, COLLINEAR_HITS, BAD_DIMENSION
    return 1;                                                            // no plane: stop the robot
  task.computeControlLaw(delta, plane.normal, v);                 // (v, omega) of F_E in F_E; no heap allocation
  //! [library]
  std::cout << "one step: e = " << task.getError().t() << ", v = " << v.t() << "\n";

  //! [simulator]
  vpRobotPandaSim sim(vpPandaModel::loadDefault());               // data/panda.yaml, found by the package
  const vpPandaPaperScene scene;                                  // config/paper.yaml's mount, board, initial pose
  scene.setUp(sim);                                               // mount, board, initial joints (IK)
  sim.setSamplingTime(0.01);                                      // each setVelocity(): 10 physics steps of 1 ms
  vpSimProximitySensorsParams params;                             // 5 mm uniform noise, seed 1
  params.samplingPeriod = 0.01;
  params.searchLength = 2.0;
  vpSimProximitySensors sensors(array, params);                   // ray-cast thin-field sensors on F_E

  vpColVector eMean(3, 0.0);                                      // mean e over the last second
  vpRobot &robot = sim;                                           // from here on, any ViSP robot
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  for (int k = 0; k < 1000; ++k) {                                // 10 s at 100 Hz
    const auto &scan = sensors.read(sim);
    if (!scan || !scan->allHit() || planeFit.estimate(*scan->measuredVector(), plane) != vpProximityPlaneEstimator::OK)
      break;
    task.computeControlLaw(*scan->measuredVector(), plane.normal, v);
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);            // the simulated time advances by 10 ms
    if (k >= 900) eMean += task.getError() / 100.0;
  }
  robot.setRobotState(vpRobot::STATE_STOP);
  //! [simulator]
  const double e = eMean.frobeniusNorm();
  std::cout << "after " << sim.getTime() << " s on the simulated Panda: |mean e over the last second| = " << 1000.0 * e
            << " mm\n";
  return sim.getTime() > 9.995 && e < 0.005 ? 0 : 1;                // the whole 10 s ran (no early break), and converged
}
