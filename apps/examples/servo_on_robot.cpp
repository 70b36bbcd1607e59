// SPDX-License-Identifier: GPL-2.0-or-later
// The proximity servo loop of Thomas & Chaumette (RA-L 2023) written against ViSP's vpRobot: the
// paper's case I (redundant array, new law, lambda = 0.8, desired distance 20 cm, n^_T from the
// plane fitted to the readings) on the simulated Panda, vpRobotPandaSim, and, with the same loop, on
// a real Panda through ViSP's vpRobotFranka.
//
//   servo_on_robot [--csv file] [--duration s]      simulated Panda, the paper's scene
//   servo_on_robot --franka <ip>                    real Panda (only where ViSP has libfranka)
//
// The vpRobotFranka branch is compiled only when ViSP was built with libfranka (VISP_HAVE_FRANKA in
// visp3/core/vpConfig.h). Debian's ViSP 3.5 is not, so on Debian (this project's CI) only the
// simulator is built. On a real robot, readSensors() below must be given your range finders' driver.
//
// Output: a CSV row per control step (t, e_1..e_3, v_x..w_z, delta_1..delta_N), and "final |e|",
// the norm of the mean task error over the last second (the readings carry 5 mm of noise in the
// simulation). Exit code 0 when it is below 5 mm (converged), 1 otherwise, 2 on a bad option.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iostream>
#include <string>

#include <visp3/core/vpConfig.h>
#include <visp3/core/vpTime.h>
#include <visp3/robot/vpRobot.h>
#ifdef VISP_HAVE_FRANKA
#include <visp3/robot/vpRobotFranka.h>
#endif

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/vpServoProximity.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>

namespace
{
using ReadSensors = std::function<bool(vpColVector &delta)>;

/*! The servo loop on any ViSP robot in velocity control, the proximity array mounted as its tool
    (set_eMc): the twist is the tool frame's, TOOL_FRAME. \p pace: wait for the period (a real
    robot; the simulator advances its own time by its sampling time at each setVelocity()).
    \return the norm of the mean e over the last second. */
double servo(vpRobot &robot, const ReadSensors &readSensors, double period, double duration, bool pace, std::ostream &csv)
{
  const vpProximityArray array = vpProximityArray::paperRedundant();   // Table I, C of eq. (9)
  vpServoProximity task(array);
  task.setLambda(0.8);
  task.setControlLaw(vpServoProximity::NEW_GENERALIZED_INVERSE);       // v = -lambda L^- e
  task.setDesiredDistance(0.20);
  vpProximityPlaneEstimator planeFit(array);
  vpProximityPlaneFit plane;
  vpColVector delta, v(6, 0.0), eMean(3, 0.0);
  const int steps = static_cast<int>(std::lround(duration / period)), last = static_cast<int>(std::lround(1.0 / period));
  csv << "t,e_1,e_2,e_3,v_x,v_y,v_z,w_x,w_y,w_z";
  for (unsigned i = 0; i < array.size(); ++i) csv << ",delta_" << i + 1;
  csv << "\n";
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  for (int k = 0; k < steps; ++k) {
    const double t0 = vpTime::measureTimeMs();
    try {
      if (!readSensors(delta) || planeFit.estimate(delta, plane) != vpProximityPlaneEstimator::OK)
        throw vpProximityException(vpProximityException::badDimension, "no plane seen");
      task.computeControlLaw(delta, plane.normal, v);                  // (v, omega) of the array, in its frame
    } catch (const vpException &ex) {
      std::cerr << "servo_on_robot: stopped at t = " << k * period << " s: " << ex.getMessage() << "\n";
      robot.setRobotState(vpRobot::STATE_STOP);
      return HUGE_VAL;
    }
    robot.setVelocity(vpRobot::TOOL_FRAME, v);
    const vpColVector e = task.getError();
    if (k >= steps - last) eMean += e / last;
    csv << k * period;
    for (const vpColVector *x : std::initializer_list<const vpColVector *>{&e, &v, &delta})
      for (unsigned i = 0; i < x->size(); ++i) csv << "," << (*x)[i];
    csv << "\n";
    if (pace) vpTime::wait(t0, 1000.0 * period);
  }
  robot.setRobotState(vpRobot::STATE_STOP);
  return eMean.frobeniusNorm();
}
}  // namespace

int main(int argc, char **argv)
{
  std::string csvFile = "servo_on_robot.csv", franka;
  double duration = 10.0;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--csv" && i + 1 < argc) csvFile = argv[++i];
    else if (a == "--duration" && i + 1 < argc) duration = std::atof(argv[++i]);
    else if (a == "--franka" && i + 1 < argc) franka = argv[++i];
    else {
      std::cerr << "usage: servo_on_robot [--csv file] [--duration s] [--franka ip]\n";
      return 2;
    }
  }
  if (!(duration >= 1.0 && duration <= 3600.0)) {
    std::cerr << "servo_on_robot: --duration " << duration << " s, allowed [1, 3600]\n";
    return 2;
  }
  std::ofstream csv(csvFile);
  csv.precision(17);
  const vpPandaPaperScene scene;  // mount, board, initial pose: config/paper.yaml's numbers
  double e = HUGE_VAL;
  if (franka.empty()) {
    // The simulated Panda: the array as its tool (as on the real robot below), the board in
    // front, 1 ms physics; each setVelocity() advances it by its default sampling time, 10 ms.
    vpRobotPandaSim sim(vpPandaModel::loadDefault());
    scene.setUp(sim, vpPandaPaperScene::Mount::Tool);                  // set_eMc(mount), the board, the initial joints
    vpSimProximitySensorsParams sp;                                    // 5 mm uniform noise, seed 1
    sp.samplingPeriod = 0.01;
    sp.searchLength = 2.0;
    sp.mount = vpSimMountFrame::Tool;                                  // the rays leave the tool frame
    vpSimProximitySensors sensors(vpProximityArray::paperRedundant(), sp);
    const ReadSensors read = [&](vpColVector &delta) {
      const auto &scan = sensors.read(sim);
      if (!scan || !scan->allHit()) return false;
      delta = *scan->measuredVector();
      return true;
    };
    e = servo(sim, read, 0.01, duration, false, csv);
  } else {
#ifdef VISP_HAVE_FRANKA
    vpRobotFranka robot(franka);
    robot.set_eMc(scene.get_flMe());                                   // the array on the flange: ViSP's tool frame
    const ReadSensors read = [](vpColVector &) {
      std::cerr << "servo_on_robot: connect your range finders in readSensors()\n";
      return false;
    };
    e = servo(robot, read, 0.01, duration, true, csv);
#else
    std::cerr << "servo_on_robot: this ViSP has no libfranka (VISP_HAVE_FRANKA undefined): simulator only\n";
    return 2;
#endif
  }
  std::cout << "final |e| (mean of the last second) = " << 1000.0 * e << " mm\n";
  return e < 0.005 ? 0 : 1;
}
