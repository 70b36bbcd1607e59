// SPDX-License-Identifier: GPL-2.0-or-later
// The stability criterion predicted without simulation: see vpCasePrediction.h.
#include <casestudy/vpCasePrediction.h>

#include <cmath>

#include <visp3/core/vpRotationMatrix.h>
#include <visp3/core/vpRxyzVector.h>

#include <visp_proximity/vpProximityException.h>

#include <casestudy/vpCaseNormalEstimate.h>
#include <casestudy/vpCaseScene.h>
#include <casestudy/vpCaseSetup.h>

namespace
{
constexpr double kDeg = M_PI / 180.0;

vpColVector planeNormal(const vpPlane &p)
{
  vpColVector n(3);
  n[0] = p.getA();
  n[1] = p.getB();
  n[2] = p.getC();
  return n;
}
}  // namespace

vpPlane vpCasePosePlane(const vpCaseConfig &cfg, vpCasePose pose)
{
  if (pose == vpCasePose::desired) return vpPlane(0.0, 1.0, 0.0, cfg.desired_distance_m);
  const vpRotationMatrix R(vpRxyzVector(cfg.initial.rx_deg * kDeg, 0.0, cfg.initial.rz_deg * kDeg));
  const vpColVector n0 = R.t() * vpColVector({0.0, 1.0, 0.0});
  return vpPlane(n0[0], n0[1], n0[2], cfg.initial.distance_m);
}

std::optional<vpStabilityResult> vpPredictStability(const vpProximityArray &trueArray, const vpProximityArray &estArray,
                                                    const vpPlane &ePlane, const vpColVector &nHat, vpCaseLaw law,
                                                    const vpColVector *deltaEst, std::string *why)
{
  const vpColVector n = planeNormal(ePlane);
  try {
    const vpColVector delta = trueArray.measure(ePlane);  // noise-free
    const vpProximityModel truth{trueArray, delta, n};
    const vpProximityModel est{estArray, deltaEst ? *deltaEst : delta, nHat};
    const vpMatrix M = law == vpCaseLaw::classical ? vpProximityStability::closedLoopClassical(truth, est)
                                                   : vpProximityStability::closedLoopNew(truth, est);
    return vpProximityStability::analyse(M);
  } catch (const vpProximityException &ex) {
    if (why) *why = ex.getStringMessage();
    return std::nullopt;
  }
}

namespace
{
// The prediction at both poses from what a run is built on: the arrays, the scene's frames, the
// board's normal and n*_T.
vpCasePrediction predict(const vpCaseConfig &cfg, const vpCaseDefinition &c, const vpProximityArray &trueArray,
                         const vpProximityArray &estArray, const vpCaseScene &scene, const vpColVector &fNormal,
                         const vpColVector &nDesired, const vpColVector &deltaStar, vpCaseLaw law)
{
  const double theta = c.normal_error_deg * M_PI / 180.0;
  const vpCaseNormalEstimate estimate(c.normal_estimate, theta, estArray, nDesired, scene.fMe_initial(), fNormal);

  vpCasePrediction out;
  for (vpCasePose pose : {vpCasePose::initial, vpCasePose::desired}) {
    const char *name = pose == vpCasePose::initial ? "initial" : "desired";
    const vpPlane plane = vpCasePosePlane(cfg, pose);
    const vpHomogeneousMatrix &fMe = pose == vpCasePose::initial ? scene.fMe_initial() : scene.fMe_desired();
    std::string why;
    vpColVector delta, nHat(3);
    try {
      delta = trueArray.measure(plane);
    } catch (const vpProximityException &ex) {
      why = ex.getStringMessage();
    }
    if (why.empty() && !estimate.estimate(planeNormal(plane), fMe, delta, nHat, &why)) why = "fitted plane: " + why;
    std::optional<vpStabilityResult> r;
    if (why.empty())
      r = vpPredictStability(trueArray, estArray, plane, nHat, law,
                             cfg.control.interaction == vpCaseInteraction::desired ? &deltaStar : nullptr, &why);
    if (r) {
      (pose == vpCasePose::initial ? out.criterionInitial : out.criterionDesired) = r->criterion;
      (pose == vpCasePose::initial ? out.lambdaMinInitial : out.lambdaMinDesired) = r->lambdaMin;
      (pose == vpCasePose::initial ? out.minReEigInitial : out.minReEigDesired) = r->minReEig;
    } else {
      out.message += (out.message.empty() ? "" : "; ") + std::string("no prediction at the ") + name + " pose: " + why;
    }
  }
  return out;
}
}  // namespace

vpCasePrediction vpPredictCase(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, vpCaseLaw law)
{
  const vpCaseDefinition &c = cfg.caseById(caseId);
  const vpCaseArrayConfig &a = cfg.array(arrayName);
  const vpProximityArray trueArray = vpCaseScene::makeArray(a, a.sensors);
  const vpProximityArray estArray = vpCaseScene::makeArray(a, c.estimatedExtrinsics(a));
  // The frames of the run (board, desired and initial poses) for the readings of theta that need
  // them (fixed_desired, fixed_in_base), as vpClosedLoop builds its estimate.
  const vpCaseScene scene(cfg, false);
  vpColVector fNormal(3);
  for (int r = 0; r < 3; ++r) fNormal[r] = scene.fMt()[r][2];
  const vpColVector nDesired = scene.fMe_desired().getRotationMatrix().t() * fNormal;
  const vpColVector deltaStar = trueArray.desiredReadings(cfg.desired_distance_m);
  return predict(cfg, c, trueArray, estArray, scene, fNormal, nDesired, deltaStar, law);
}

vpCasePrediction vpPredictCase(const vpCaseSetup &setup)
{
  return predict(setup.config(), setup.caseDefinition(), setup.trueArray(), setup.estimatedArray(), setup.scene(),
                 setup.boardNormal(), setup.desiredNormal(), setup.desiredReadings(), setup.law());
}
