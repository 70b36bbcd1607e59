// SPDX-License-Identifier: GPL-2.0-or-later
// The C++ side of test_reference.py: a fixed sequence of calls of the servo library and the
// simulator, printed as "key: v1 v2 ..." with every double in hexadecimal (%a, exact). The inputs
// are printed too, so that the Python side makes the same calls on the same bits and compares
// every result for equality (not within a tolerance).
#include <cinttypes>
#include <cstdio>
#include <string>

#include <visp3/core/vpMath.h>

#include <visp_proximity/sim/vpPandaModel.h>
#include <visp_proximity/sim/vpPandaPaperScene.h>
#include <visp_proximity/sim/vpRobotPandaSim.h>
#include <visp_proximity/sim/vpSceneRenderer.h>
#include <visp_proximity/sim/vpSimProximitySensors.h>
#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>
#include <visp_proximity/vpProximityStability.h>
#include <visp_proximity/vpServoProximity.h>

namespace
{
void put(const std::string &key, const double *x, unsigned int n)
{
  std::printf("%s:", key.c_str());
  for (unsigned int i = 0; i < n; ++i) std::printf(" %a", x[i]);
  std::printf("\n");
}
void put(const std::string &key, double x) { put(key, &x, 1); }
void put(const std::string &key, const vpArray2D<double> &m) { put(key, m.data, m.size()); }
template <typename E>
void putEigen(const std::string &key, const E &m)
{
  // row-major, as NumPy's arrays
  std::printf("%s:", key.c_str());
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) std::printf(" %a", m(i, j));
  std::printf("\n");
}
}  // namespace

int main()
{
  const vpPandaModel panda = vpPandaModel::loadDefault();
  const vpPandaPaperScene scene;
  vpColVector qn = vpPandaModel::getQNeutral();
  const vpMatrix eJe = panda.get_eJe(qn, scene.get_flMe());
  put("eJe", eJe);
  put("qNeutral", qn);
  put("flMe", scene.get_flMe());

  // The plane in F_E: normal tilted from (0, 1, 0), distance 0.3 m; the estimate turned about z.
  vpColVector n(3), nHat(3);
  n[0] = 0.1;
  n[1] = 0.98;
  n[2] = -0.05;
  n.normalize();
  const double th = vpMath::rad(5.0);
  nHat[0] = std::cos(th) * n[0] - std::sin(th) * n[1];
  nHat[1] = std::sin(th) * n[0] + std::cos(th) * n[1];
  nHat[2] = n[2];
  put("n", n);
  put("nHat", nHat);
  const vpPlane plane(n[0], n[1], n[2], 0.3);

  for (const std::string arrayName : {"minimal", "redundant"}) {
    const vpProximityArray a = arrayName == "minimal" ? vpProximityArray::paperMinimal() : vpProximityArray::paperRedundant();
    std::vector<vpRingExtrinsics> ext = a.getExtrinsics();
    for (std::size_t i = 0; i < ext.size(); ++i) ext[i].alpha += vpMath::rad(ext[i].d > 0 ? 3.0 : -3.0);
    const vpProximityArray est = a.withExtrinsics(ext);
    const std::string p = arrayName + ".";
    const vpColVector delta = a.measure(plane);
    vpColVector noisy = delta;
    for (unsigned int i = 0; i < noisy.size(); ++i) noisy[i] += 0.001 * (i % 2 ? -1.0 : 1.0) * (1.0 + i);
    put(p + "delta", delta);
    put(p + "noisy", noisy);
    put(p + "estAlpha", est.getExtrinsics()[0].alpha);
    put(p + "deltaStar", a.desiredReadings(0.2));
    put(p + "error", a.error(noisy, a.desiredReadings(0.2)));
    put(p + "L", a.interactionMatrix(noisy, nHat));
    put(p + "sensor0.interaction", a.getSensor(0).interaction(delta[0], n));
    const vpProximityPlaneFit fit = vpProximityPlaneEstimator(est).estimate(noisy);
    put(p + "fit.normal", fit.normal);
    put(p + "fit.distance", fit.distance);
    put(p + "fit.residual", fit.residual);

    for (const std::string lawName : {"classical", "new"}) {
      const auto law = lawName == "classical" ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                              : vpServoProximity::NEW_GENERALIZED_INVERSE;
      const std::string q = p + lawName + ".";
      vpServoProximity task(est);
      task.setLambda(0.8);
      task.setControlLaw(law);
      task.setDesiredDistance(0.2);
      put(q + "v", task.computeControlLaw(noisy, nHat));
      put(q + "e", task.getError());
      put(q + "inverse", task.getInverse());
      vpProximityStabilityWorkspace ws;
      vpProximityStability::evaluate(a, delta, n, task, ws);
      put(q + "ws.criterion", ws.criterion());
      put(q + "ws.lambdaMin", ws.lambdaMin());
      put(q + "ws.minReEig", ws.minReEig());
      putEigen(q + "ws.M", ws.M);
      vpProximityStability::evaluate(a, est, delta, n, noisy, nHat, law, ws);
      put(q + "wsFull.criterion", ws.criterion());
      putEigen(q + "wsFull.M", ws.M);
      const vpProximityModel tm{a, delta, n}, em{est, noisy, nHat};
      const vpMatrix M = law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE ? vpProximityStability::closedLoopClassical(tm, em)
                                                                         : vpProximityStability::closedLoopNew(tm, em);
      put(q + "closedLoop", M);
      const vpStabilityResult r = vpProximityStability::analyse(M);
      put(q + "analyse.criterion", r.criterion);
      put(q + "analyse.lambdaMin", r.lambdaMin);
      put(q + "analyse.minReEig", r.minReEig);
      const vpStabilityResult g = law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                      ? vpProximityStability::gershgorinClassical(tm, em)
                                      : vpProximityStability::gershgorinNew(tm, em);
      put(q + "gershgorin.criterion", g.criterion);
      // joint space
      task.set_eJe(eJe);
      const vpColVector qdot = task.computeJointControlLaw(noisy, nHat);
      put(q + "qdot", qdot);
      put(q + "P", task.getI_WpW());
      vpColVector de2dt(7);
      for (unsigned int i = 0; i < 7; ++i) de2dt[i] = 0.01 * (1.0 + i);
      put(q + "secondary", task.secondaryTask(de2dt));
      put(q + "jla", task.secondaryTaskJointLimitAvoidance(qn, qdot, panda.getQMin(), panda.getQMax()));
    }
  }

  // The simulated Panda in the paper's scene: five control periods of a constant twist.
  vpRobotPandaSim robot(panda);
  scene.setUp(robot);
  robot.setSamplingTime(0.01);
  robot.setRobotState(vpRobot::STATE_VELOCITY_CONTROL);
  vpColVector v(6);
  v[0] = 0.01;
  v[1] = -0.02;
  v[2] = 0.015;
  v[3] = 0.05;
  v[4] = -0.03;
  v[5] = 0.02;
  vpSimProximitySensors sensors(vpProximityArray::paperMinimal());
  for (int k = 0; k < 5; ++k) {
    robot.setVelocity(vpRobot::END_EFFECTOR_FRAME, v);
    const auto &scan = sensors.read(robot);
    put("robot.measured." + std::to_string(k), *scan->measuredVector());
  }
  vpColVector qv;
  robot.getPosition(vpRobot::JOINT_STATE, qv);
  put("robot.q", qv);
  robot.getPosition(vpRobot::END_EFFECTOR_FRAME, qv);
  put("robot.pose", qv);
  put("robot.time", robot.getTime());
  put("robot.eJe", robot.get_eJe());
  put("robot.fJe", robot.get_fJe());
  put("robot.fMe", robot.get_fMe());
  put("robot.planeInE", std::array<double, 4>{robot.getTargetPlaneInE().getA(), robot.getTargetPlaneInE().getB(),
                                              robot.getTargetPlaneInE().getC(), robot.getTargetPlaneInE().getD()}
                            .data(),
      4);
  vpSceneSnapshot snap;
  robot.fillSnapshot(snap);
  sensors.fillSnapshot(snap);
  vpSceneViewpoint vp;
  vp.width = 320;
  vp.height = 240;
  const cv::Mat img = vpSceneRenderer(vp).render(snap);
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a 64 of the BGR bytes, row by row
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols * 3; ++x) {
      h ^= img.ptr<unsigned char>(y)[x];
      h *= 1099511628211ULL;
    }
  std::printf("render.fnv1a: %" PRIu64 "\n", h);
  return 0;
}
