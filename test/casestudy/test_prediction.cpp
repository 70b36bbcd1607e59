// SPDX-License-Identifier: GPL-2.0-or-later
// vpPredictCase and vpCasePosePlane (the criterion predicted without simulation) checked against
// the paper's equations written out in vpTestPaperModel.h (Thomas & Chaumette, RA-L 2023, Sections
// II-III), not through vpProximityStability, vpProximityKernel or vpProximityArray: the readings of a ray on
// a plane, beta_i and m_beta_i (eq. (8), (11)), L_e (eq. (7), (10)), the pseudo-inverse of L^_e
// computed numerically (eq. (12); the closed form P L^- of eq. (19) is checked against it), the
// generalized inverse L^- (eq. (20)), M_p and M_n (eq. (14), (28), (29)) and the Gershgorin
// criterion (eq. (16)-(18)). The initial plane is built here from the configuration's keys and
// checked against the plane the simulator starts from (the scene's frames and the first CSV row of
// a kinematic run); with noise-free readings the prediction at the initial pose is the first
// logged criterion, and the prediction at the desired pose is where the logged criterion of a
// converged run ends.
#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpCasePrediction.h>
#include <casestudy/vpCaseRunner.h>
#include <casestudy/vpCaseScene.h>

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "vpTestCaseStudy.h"
#include "vpTestPaperModel.h"
#include "vpTestTempDir.h"

namespace fs = std::filesystem;
using vpprox_test::CsvTable;
using vpprox_test::paperConfig;
using vpprox_test::readCsvTable;
using vpprox_test::runSpec;
using namespace vpprox_test::paper;

namespace
{
struct TempDir : vpprox_test::TempDir {
  explicit TempDir(const std::string &name) : vpprox_test::TempDir("prediction", name) {}
};

/* The target plane in F_E from the configuration's keys: at the desired pose y_E = -desired.distance_m
   (n = (0, 1, 0)); at the initial pose, F_E is the desired frame moved back to initial.distance_m
   and turned by R = R_x(rx) R_z(rz) (vpRxyzVector(rx, 0, rz)), so the plane's normal in the turned
   frame is R^T (0, 1, 0) and its distance initial.distance_m. */
Plane desiredPlane(const vpCaseConfig &cfg) { return {Vec3(0.0, 1.0, 0.0), cfg.desired_distance_m}; }
Plane initialPlane(const vpCaseConfig &cfg)
{
  const Mat3 R = rotX(cfg.initial.rx_deg * kDeg) * rotZ(cfg.initial.rz_deg * kDeg);
  return {R.transpose() * Vec3(0.0, 1.0, 0.0), cfg.initial.distance_m};
}

/* The whole prediction at one pose, from the equations above: L_e of the true sensors at their
   noise-free readings and the true normal; L^_e of the estimated sensors (the case's model
   errors) at the same readings (control.interaction current) or at delta* of the true sensors
   (desired), with n^_T = R_z(theta) n_T (normal_estimate rotated_true); M = L_e L^_e^+ (classical,
   eq. (14)) or L_e L^_e^- (new, eq. (29)). Also checks eq. (19) and L^_e L^_e^- = I on the way. */
Gershgorin paperPrediction(const vpCaseConfig &cfg, int caseId, const std::string &arrayName, vpCaseLaw law, const Plane &plane)
{
  const vpCaseDefinition &c = cfg.caseById(caseId);
  EXPECT_EQ(c.normal_estimate, vpNormalEstimate::rotatedTrue) << "this check writes out n^_T = R_z(theta) n_T only";
  const vpCaseArrayConfig &a = cfg.array(arrayName);
  const vpCaseModelError err = c.modelError(a.name, a.sensors.size());
  const std::vector<Sensor> sTrue = sensorsOf(a), sEst = sensorsOf(a, &err);
  const Eigen::MatrixXd C = cOf(a);
  const Eigen::VectorXd delta = readings(sTrue, plane);
  const Eigen::VectorXd deltaStar = readings(sTrue, desiredPlane(cfg));
  const Vec3 nHat = rotZ(c.normal_error_deg * kDeg) * plane.n;

  const Interaction truth = interaction(sTrue, C, delta, plane.n);
  const Interaction est =
      interaction(sEst, C, cfg.control.interaction == vpCaseInteraction::desired ? deltaStar : delta, nHat);
  const Mat63 Lminus = generalizedInverse(est);
  const Mat63 Lplus = pseudoInverse(est.L);
  // L^ L^- = I3 (a right inverse of the 3x6 matrix of rank 3) and L^+ = P^ L^- (eq. (19)).
  EXPECT_LT((est.L * Lminus - Mat3::Identity()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((projector(nHat) * Lminus - Lplus).cwiseAbs().maxCoeff(), 1e-12 * Lplus.cwiseAbs().maxCoeff());
  const Mat3 M = law == vpCaseLaw::classical ? Mat3(truth.L * Lplus) : Mat3(truth.L * Lminus);
  return gershgorin(M);
}

std::string label(int caseId, const std::string &array, vpCaseLaw law, const vpCaseConfig &cfg)
{
  return "case " + std::to_string(caseId) + ", " + array + ", " + toString(law) + ", interaction " +
         (cfg.control.interaction == vpCaseInteraction::desired ? "desired" : "current");
}

const vpCaseLaw kLaws[] = {vpCaseLaw::classical, vpCaseLaw::newLaw};
const char *const kArrays[] = {"minimal", "redundant"};

}  // namespace

// ---- the initial plane -----------------------------------------------------------------------

/* vpCasePosePlane is the plane built here from the keys (n = R^T (0, 1, 0), not R (0, 1, 0)), and
   that plane is the one the simulator starts from: the board (scene.target.*) seen from the
   initial pose of F_E (the frames the plants start at), and the first row of a kinematic run (its
   true normal n_T and its noise-free readings, against the readings computed here). Paper's
   angles and asymmetric ones (where R n and R^T n differ in every component). */
TEST(CasePredictionPlane, InitialPlaneFromTheKeysIsTheSimulatorsStart)
{
  const TempDir dir("initial-plane");
  for (const std::vector<std::string> &sets :
       {std::vector<std::string>{}, std::vector<std::string>{"initial.rx_deg=15", "initial.rz_deg=-12"},
        std::vector<std::string>{"initial.rx_deg=-8", "initial.rz_deg=20", "initial.distance_m=0.45"}}) {
    std::vector<std::string> all = sets;
    all.insert(all.end(), {"sensors.noise_amplitude_m=0", "control.duration_s=0.02", "stop.convergence_hold_s=0.02"});
    const vpCaseConfig cfg = paperConfig(all);
    const std::string name = "rx " + std::to_string(cfg.initial.rx_deg) + ", rz " + std::to_string(cfg.initial.rz_deg);
    SCOPED_TRACE(name);
    const Plane p0 = initialPlane(cfg);
    const Mat3 R = rotX(cfg.initial.rx_deg * kDeg) * rotZ(cfg.initial.rz_deg * kDeg);
    ASSERT_GT((R * Vec3(0, 1, 0) - p0.n).norm(), 0.05) << "R n and R^T n must differ for this check to bite";

    // vpCasePosePlane (the prediction's planes).
    const vpPlane pi = vpCasePosePlane(cfg, vpCasePose::initial), pd = vpCasePosePlane(cfg, vpCasePose::desired);
    EXPECT_LT((Vec3(pi.getA(), pi.getB(), pi.getC()) - p0.n).norm(), 1e-15);
    EXPECT_NEAR(pi.getD(), p0.D, 1e-15);
    EXPECT_LT((Vec3(pd.getA(), pd.getB(), pd.getC()) - Vec3(0, 1, 0)).norm(), 1e-15);
    EXPECT_NEAR(pd.getD(), cfg.desired_distance_m, 1e-15);

    // The scene's frames: the board's face z_T = 0 of F_T seen from F_E at the initial pose:
    // n_E = R_E^T z_T, D = z_T . (t_E - t_T); at the desired pose n_E = (0, 1, 0), D = desired.distance_m.
    const vpCaseScene scene(cfg, false);
    for (const vpCasePose pose : {vpCasePose::initial, vpCasePose::desired}) {
      const vpHomogeneousMatrix &fMe = pose == vpCasePose::initial ? scene.fMe_initial() : scene.fMe_desired();
      Vec3 zT, tT, tE;
      Mat3 RE;
      for (int r = 0; r < 3; ++r) {
        zT(r) = scene.fMt()[r][2];
        tT(r) = scene.fMt()[r][3];
        tE(r) = fMe[r][3];
        for (int k = 0; k < 3; ++k) RE(r, k) = fMe[r][k];
      }
      const Plane expect = pose == vpCasePose::initial ? p0 : desiredPlane(cfg);
      EXPECT_LT((RE.transpose() * zT - expect.n).norm(), 1e-12) << (pose == vpCasePose::initial ? "initial" : "desired");
      EXPECT_NEAR(zT.dot(tE - tT), expect.D, 1e-12) << (pose == vpCasePose::initial ? "initial" : "desired");
      // The initial frame is the desired one turned by R (about the desired frame's origin moved back).
      if (pose == vpCasePose::initial) {
        Mat3 Rd;
        for (int r = 0; r < 3; ++r)
          for (int k = 0; k < 3; ++k) Rd(r, k) = scene.fMe_desired()[r][k];
        EXPECT_LT((Rd.transpose() * RE - R).cwiseAbs().maxCoeff(), 1e-12) << "F_E(initial) = F_E(desired) R";
      }
    }

    // The first row of a kinematic run: n_T and the noise-free readings of the true array.
    for (const char *array : kArrays) {
      const fs::path csv = dir / (std::string(array) + ".csv");
      const vpRunResult res = runCase(cfg, runSpec(1, array, vpCaseLaw::classical, vpCasePlantKind::kinematic, csv.string()));
      const CsvTable c = readCsvTable(csv.string());
      ASSERT_GE(c.size(), 1u) << res.message;
      EXPECT_EQ(c.at(0, "t"), 0.0);
      EXPECT_LT((Vec3(c.at(0, "n_x"), c.at(0, "n_y"), c.at(0, "n_z")) - p0.n).norm(), 1e-12) << array;
      const Eigen::VectorXd delta = readings(sensorsOf(cfg.array(array)), p0);
      for (Eigen::Index i = 0; i < delta.size(); ++i)
        EXPECT_NEAR(c.at(0, "delta_true_", static_cast<int>(i + 1)), delta(i), 1e-12) << array << ", sensor " << i + 1;
      // ... and the run's initial pose is the scene's.
      const vpHomogeneousMatrix row0 = vpprox_test::poseOfRow(c, 0);
      for (int r = 0; r < 3; ++r)
        for (int k = 0; k < 4; ++k) EXPECT_NEAR(row0[r][k], scene.fMe_initial()[r][k], 1e-12) << array;
    }
  }
}

// ---- the prediction against the equations ---------------------------------------------------

/* vpPredictCase's criterion and lambda_m at the initial and the desired pose equal the paper's
   equations written out here, to 1e-12: cases II (all errors), III (extrinsics only) and IV (normal
   error only), both arrays, both laws, L^_e at the current readings and at delta*; for the paper's
   initial pose and an asymmetric one. The values are printed. Also: the laws differ where the
   paper says they do (case IV: classical far below the new law; case III: identical, eq. (39)),
   and L^_e at delta* changes the initial prediction (not the desired one, where delta = delta*). */
TEST(CasePrediction, MatchesThePaperEquationsAtBothPoses)
{
  int compared = 0;
  for (const std::vector<std::string> &pose : {std::vector<std::string>{}, std::vector<std::string>{"initial.rx_deg=15", "initial.rz_deg=-12"}})
    for (const char *interaction : {"current", "desired"}) {
      std::vector<std::string> sets = pose;
      sets.push_back(std::string("control.interaction=") + interaction);
      const vpCaseConfig cfg = paperConfig(sets);
      for (int caseId : {2, 3, 4})
        for (const char *array : kArrays)
          for (const vpCaseLaw law : kLaws) {
            const std::string name = label(caseId, array, law, cfg) + ", rx " + std::to_string(cfg.initial.rx_deg) + ", rz " +
                                     std::to_string(cfg.initial.rz_deg);
            SCOPED_TRACE(name);
            const vpCasePrediction p = vpPredictCase(cfg, caseId, array, law);
            ASSERT_TRUE(p.criterionInitial && p.criterionDesired && p.lambdaMinInitial && p.lambdaMinDesired) << p.message;
            const Gershgorin gi = paperPrediction(cfg, caseId, array, law, initialPlane(cfg));
            const Gershgorin gd = paperPrediction(cfg, caseId, array, law, desiredPlane(cfg));
            std::printf("[ info ] %-62s initial %.6f (lambda_m %.6f)  desired %.6f (lambda_m %.6f)\n", name.c_str(),
                        gi.criterion, gi.lambdaMin, gd.criterion, gd.lambdaMin);
            EXPECT_NEAR(*p.criterionInitial, gi.criterion, 1e-12);
            EXPECT_NEAR(*p.lambdaMinInitial, gi.lambdaMin, 1e-12);
            EXPECT_NEAR(*p.criterionDesired, gd.criterion, 1e-12);
            EXPECT_NEAR(*p.lambdaMinDesired, gd.lambdaMin, 1e-12);
            ++compared;
          }
    }
  EXPECT_EQ(compared, 2 * 2 * 3 * 2 * 2);
}

/* The checks above can fail: the written-out prediction tells apart the confusions a prediction can
   make. Estimated extrinsics in L_e(true) (case II: M = L^ L^^+ = I, criterion 1); the initial
   plane's normal R n instead of R^T n; the desired-pose prediction taken at the initial pose; L^_e
   at the current readings when the configuration says desired. Each gives another criterion
   (by more than 1e-3) than the right one in at least one of the configurations above. */
TEST(CasePrediction, TheWrittenOutPredictionSeparatesTheConfusions)
{
  const vpCaseConfig cfg = paperConfig();
  const vpCaseConfig cfgDesired = paperConfig({"control.interaction=desired"});
  for (const char *array : kArrays)
    for (const vpCaseLaw law : kLaws) {
      SCOPED_TRACE(std::string(array) + ", " + toString(law));
      const double right = paperPrediction(cfg, 2, array, law, initialPlane(cfg)).criterion;
      EXPECT_LT(right, 1.0 - 1e-3) << "case II's model errors show in M";
      // R n instead of R^T n.
      const Mat3 R = rotX(cfg.initial.rx_deg * kDeg) * rotZ(cfg.initial.rz_deg * kDeg);
      const Plane wrong{R * Vec3(0, 1, 0), cfg.initial.distance_m};
      EXPECT_GT(std::fabs(paperPrediction(cfg, 2, array, law, wrong).criterion - right), 1e-3);
      // The desired pose is not the initial one.
      EXPECT_GT(std::fabs(paperPrediction(cfg, 2, array, law, desiredPlane(cfg)).criterion - right), 1e-3);
      // L^_e at delta* at the initial pose.
      EXPECT_GT(std::fabs(paperPrediction(cfgDesired, 2, array, law, initialPlane(cfg)).criterion - right), 1e-3);
    }
}

// ---- the prediction against the simulation --------------------------------------------------

/* With sensors.noise_amplitude_m = 0, the prediction at the initial pose is the criterion of the
   first CSV row of the kinematic run (the same instant, the same noise-free readings), to 1e-12:
   every case, both arrays, both laws, both interactions. */
TEST(CasePredictionRuns, InitialPredictionIsTheFirstLoggedCriterion)
{
  const TempDir dir("first-row");
  int compared = 0;
  for (const char *interaction : {"current", "desired"}) {
    const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0", "control.duration_s=0.02", "stop.convergence_hold_s=0.02",
                                          std::string("control.interaction=") + interaction});
    for (const vpCaseDefinition &k : cfg.cases)
      for (const char *array : kArrays)
        for (const vpCaseLaw law : kLaws) {
          const std::string name = label(k.id, array, law, cfg);
          SCOPED_TRACE(name);
          const fs::path csv = dir / "run.csv";
          const vpRunResult res = runCase(cfg, runSpec(k.id, array, law, vpCasePlantKind::kinematic, csv.string()));
          const CsvTable c = readCsvTable(csv.string());
          ASSERT_GE(c.size(), 1u) << res.message;
          const vpCasePrediction p = vpPredictCase(cfg, k.id, array, law);
          ASSERT_TRUE(p.criterionInitial && p.lambdaMinInitial) << p.message;
          EXPECT_NEAR(*p.criterionInitial, c.at(0, "criterion"), 1e-12);
          EXPECT_NEAR(*p.lambdaMinInitial, c.at(0, "lambda_min"), 1e-12);
          ++compared;
        }
  }
  EXPECT_EQ(compared, 2 * 4 * 2 * 2);
}

/* The prediction at the desired pose is where the logged criterion of a converged noise-free run
   ends: the task controls the plane's distance and tilt in F_E, the only things the criterion
   depends on (the free motions, in the plane and about its normal, change neither the readings
   nor n_T), so at convergence the sensors see the desired pose. Runs of 40 s on the kinematic plant
   (|e_true| ends between 1e-12 and 1e-7 m), cases II, III, IV, both arrays, both laws: the last
   row's criterion is within 1e-7 of the prediction (measured: 1e-13 to 2e-8) and 1e-4 times closer
   than the first row's (0.005 to 0.16 away), for every run that converges (all 12 were measured
   to; at least 10 required). */
TEST(CasePredictionRuns, DesiredPredictionIsWhereAConvergedRunEnds)
{
  const TempDir dir("last-row");
  const vpCaseConfig cfg = paperConfig({"sensors.noise_amplitude_m=0", "control.duration_s=40"});
  int converged = 0;
  for (int caseId : {2, 3, 4})
    for (const char *array : kArrays)
      for (const vpCaseLaw law : kLaws) {
        const std::string name = label(caseId, array, law, cfg);
        SCOPED_TRACE(name);
        const fs::path csv = dir / "run.csv";
        const vpRunResult res = runCase(cfg, runSpec(caseId, array, law, vpCasePlantKind::kinematic, csv.string()));
        const CsvTable c = readCsvTable(csv.string());
        ASSERT_GE(c.size(), 2u) << res.message;
        const vpCasePrediction p = vpPredictCase(cfg, caseId, array, law);
        ASSERT_TRUE(p.criterionDesired) << p.message;
        const double first = std::fabs(c.at(0, "criterion") - *p.criterionDesired);
        const double last = std::fabs(c.at(c.size() - 1, "criterion") - *p.criterionDesired);
        std::printf("[ info ] %-50s %-13s predicted at the desired pose %.6f, |logged - predicted| first row %.3g, "
                    "last row %.3g (|e_true| %.3g m)\n",
                    name.c_str(), toString(res.status), *p.criterionDesired, first, last, res.finalErrorTrue);
        if (res.status != vpRunStatus::Converged) continue;
        ++converged;
        EXPECT_LT(last, 1e-7);
        EXPECT_LT(last, 1e-4 * first) << "the logged criterion moved to the prediction";
      }
  EXPECT_GE(converged, 10);
}
