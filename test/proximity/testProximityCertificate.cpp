// SPDX-License-Identifier: GPL-2.0-or-later
// Certified domains of attraction (vpProximityCertificate): the floating-point model against the
// library's closed loop (eq. (14), (28)-(29)), the Lyapunov equation, and the certificates against
// independent checks: sampled points where P M + M^T P is not positive definite and the region's
// boundary must lie outside {V < c}, and trajectories of the closed loop started inside must keep
// V decreasing and converge. A wrong certificate fails these tests.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include <visp3/core/vpExponentialMap.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMath.h>

#include <visp_proximity/vpProximityCertificate.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityStability.h>

namespace
{
using Cert = vpProximityCertificate;

vpColVector toCol(const Eigen::Vector3d &v) { return vpColVector({v(0), v(1), v(2)}); }

// The estimated array of a problem at one model error (rings: +a on d > 0, -a on d < 0, r, d scaled).
vpProximityArray estimated(const vpProximityArray &a, double aoffDeg, double rs, double ds)
{
  std::vector<vpRingExtrinsics> ex = a.getExtrinsics();
  for (vpRingExtrinsics &x : ex) {
    x.alpha += vpMath::rad(aoffDeg) * (x.d >= 0.0 ? 1.0 : -1.0);
    x.r *= rs;
    x.d *= ds;
  }
  return a.withExtrinsics(ex);
}

Cert::Problem problem(bool redundant, bool classical, double thetaDeg, double aoff = 0.0, double scale = 1.0)
{
  Cert::Problem pb;
  pb.trueArray = redundant ? vpProximityArray::paperRedundant() : vpProximityArray::paperMinimal();
  pb.law = classical ? vpServoProximity::CLASSICAL_PSEUDO_INVERSE : vpServoProximity::NEW_GENERALIZED_INVERSE;
  pb.errors.theta_deg = {thetaDeg, thetaDeg};
  pb.errors.alpha_offset_deg = {aoff, aoff};
  pb.errors.r_scale = pb.errors.d_scale = {scale, scale};
  return pb;
}

double minEig(const Eigen::Matrix3d &S)
{
  return Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(S, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
}

// The twist of the law at the plane (D, n) (F_E), through the library's own task, for the
// trajectory checks: v = -lambda L^^ e with n^ = R_z(theta) n.
vpColVector twistAt(const Cert::Problem &pb, double thetaDeg, const vpProximityArray &est, double D,
                    const vpColVector &n)
{
  vpServoProximity task(est);
  task.setLambda(pb.lambda);
  task.setControlLaw(pb.law);
  task.setDesiredReadings(pb.trueArray.desiredReadings(pb.desiredDistance));
  const vpColVector delta = pb.trueArray.measure(vpPlane(n[0], n[1], n[2], D));
  const double t = vpMath::rad(thetaDeg);
  const vpColVector nh({std::cos(t) * n[0] - std::sin(t) * n[1], std::sin(t) * n[0] + std::cos(t) * n[1], n[2]});
  vpColVector v;
  task.computeControlLaw(delta, nh, v);
  return v;
}
}  // namespace

// The model of the proof, in floating point, is the library's M = L_e(true) L^^ (eq. (28)/(29)).
TEST(ProximityCertificate, ModelEqualsTheLibrarysClosedLoop)
{
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (bool redundant : {false, true})
    for (bool classical : {false, true})
      for (int k = 0; k < 50; ++k) {
        const double D = 0.35 + 0.15 * U(rng), rx = 25 * U(rng), rz = 25 * U(rng), th = 20 * U(rng),
                     ao = 15 * U(rng), rs = 1.0 + 0.2 * U(rng), ds = 1.0 + 0.2 * U(rng);
        const Cert::Problem pb = problem(redundant, classical, th, ao, rs);
        Eigen::Vector3d e;
        Eigen::Matrix3d M;
        ASSERT_TRUE(Cert::evaluate(pb, D, rx, rz, th, ao, rs, ds, e, M));
        const vpColVector n = toCol(Cert::planeNormal(rx, rz));
        const vpColVector delta = pb.trueArray.measure(vpPlane(n[0], n[1], n[2], D));
        const double t = vpMath::rad(th);
        const vpColVector nh({std::cos(t) * n[0] - std::sin(t) * n[1], std::sin(t) * n[0] + std::cos(t) * n[1], n[2]});
        vpProximityStabilityWorkspace ws;
        ASSERT_EQ(vpProximityStability::evaluate(pb.trueArray, estimated(pb.trueArray, ao, rs, ds), delta, n, delta, nh,
                                                 pb.law, ws),
                  vpProximityStability::OK);
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) EXPECT_NEAR(M(i, j), ws.M(i, j), 1e-10 * (1.0 + std::fabs(ws.M(i, j))));
        const vpColVector eLib = pb.trueArray.error(delta, pb.trueArray.desiredReadings(pb.desiredDistance));
        for (int i = 0; i < 3; ++i) EXPECT_NEAR(e(i), eLib[i], 1e-12);
      }
}

TEST(ProximityCertificate, PlaneNormalIsTheCaseStudysConvention)
{
  // n = R^T (0, 1, 0) with R = Rxyz(rx, 0, rz), as the initial pose of the case study
  const vpRotationMatrix R(vpRxyzVector(vpMath::rad(10), 0.0, vpMath::rad(-17)));
  const vpColVector n = R.t() * vpColVector({0.0, 1.0, 0.0});
  const Eigen::Vector3d m = Cert::planeNormal(10, -17);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(m(i), n[i], 1e-15);
}

TEST(ProximityCertificate, LyapunovSolvesTheEquation)
{
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-0.4, 0.4);
  for (int k = 0; k < 100; ++k) {
    Eigen::Matrix3d M = Eigen::Matrix3d::Identity();
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) += U(rng);
    Eigen::Matrix3d P;
    const bool stable = Eigen::ComplexEigenSolver<Eigen::Matrix3d>(M).eigenvalues().real().minCoeff() > 0.0;
    ASSERT_EQ(Cert::lyapunov(M, P), stable);
    if (!stable) continue;
    EXPECT_LT((M.transpose() * P + P * M - 2.0 * Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_GT(minEig(P), 0.0);
  }
  Eigen::Matrix3d Munstable = Eigen::Matrix3d::Identity();
  Munstable(2, 2) = -0.1;
  Eigen::Matrix3d P;
  EXPECT_FALSE(Cert::lyapunov(Munstable, P));
}

// The certificate against independent checks of its two claims: on {V < c} P M + M^T P > 0 (every
// sampled point where it is not lies at V >= c), and {V < c} does not reach the region's faces.
TEST(ProximityCertificate, NoSampledCounterExampleInsideTheSet)
{
  const Cert::Region region{{0.10, 0.70}, {-35, 35}, {-35, 35}};
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int counterExamplesSeen = 0;
  struct Model {
    double theta, aoff, scale;
  };
  // case IV, case III and a normal error beyond the paper's
  for (const Model md : {Model{27.0, 0.0, 1.0}, Model{0.0, 18.0, 1.2}, Model{50.0, 0.0, 1.0}})
  for (bool redundant : {false, true})
    for (bool classical : {false, true}) {
      const Cert::Problem pb = problem(redundant, classical, md.theta, md.aoff, md.scale);
      Cert::Options opt;
      opt.maxBoxes = 20000;
      const Cert::Result r = Cert::certify(pb, region, opt);
      if (r.outcome == Cert::NOT_LOCALLY_STABLE) continue;
      ASSERT_EQ(r.outcome, Cert::CERTIFIED) << r.message;
      EXPECT_GT(r.c, 0.0);
      EXPECT_GT(r.rate, 0.0);
      EXPECT_LT((r.R.transpose() * r.R - r.P).norm(), 1e-12);
      for (int k = 0; k < 8000; ++k) {
        double D = region.distance_m.lo + U(rng) * region.distance_m.width();
        double rx = region.rx_deg.lo + U(rng) * region.rx_deg.width();
        double rz = region.rz_deg.lo + U(rng) * region.rz_deg.width();
        if (k % 4 == 0) {  // a point on a face of the region
          const int face = k / 4 % 6;
          const double *bounds[3][2] = {{&region.distance_m.lo, &region.distance_m.hi},
                                        {&region.rx_deg.lo, &region.rx_deg.hi},
                                        {&region.rz_deg.lo, &region.rz_deg.hi}};
          double *x[3] = {&D, &rx, &rz};
          *x[face / 2] = *bounds[face / 2][face % 2];
          EXPECT_GE(r.value(pb, D, rx, rz), r.c) << "a face point inside the set";
          continue;
        }
        Eigen::Vector3d e;
        Eigen::Matrix3d M;
        std::string why;
        const bool ok = Cert::evaluate(pb, D, rx, rz, md.theta, md.aoff, md.scale, md.scale, e, M, &why);
        const bool pd = ok && minEig(r.P * M + M.transpose() * r.P) > 0.0;
        if (!pd) {
          ++counterExamplesSeen;
          EXPECT_GE(r.value(pb, D, rx, rz), r.c) << "Q not > 0 inside the set at " << D << ", " << rx << ", " << rz;
        }
      }
    }
  // Some of these models have planes of the region where Q is not positive definite: the check
  // above is not vacuous.
  EXPECT_GT(counterExamplesSeen, 0);
}

// Trajectories of the closed loop (the library's law, the plane moved by exp(v dt)) started inside
// the certified set keep V decreasing and converge.
TEST(ProximityCertificate, TrajectoriesFromInsideConverge)
{
  const Cert::Region region{{0.10, 0.70}, {-35, 35}, {-35, 35}};
  for (bool classical : {false, true}) {
    const Cert::Problem pb = problem(false, classical, 10.0, 10.0, 1.2);  // case II, minimal array
    Cert::Options opt;
    opt.maxBoxes = 50000;
    const Cert::Result r = Cert::certify(pb, region, opt);
    ASSERT_EQ(r.outcome, Cert::CERTIFIED) << r.message;
    const vpProximityArray est = estimated(pb.trueArray, 10.0, 1.2, 1.2);
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> U(0.0, 1.0);
    int inside = 0;
    for (int k = 0; k < 400 && inside < 25; ++k) {
      const double D0 = region.distance_m.lo + U(rng) * region.distance_m.width();
      const double rx = region.rx_deg.lo + U(rng) * region.rx_deg.width();
      const double rz = region.rz_deg.lo + U(rng) * region.rz_deg.width();
      if (!r.contains(pb, D0, rx, rz)) continue;
      ++inside;
      // the plane in F_E under F_E's motion: n' = R^T n, D' = D + n . p for the displacement (R, p)
      vpColVector n = toCol(Cert::planeNormal(rx, rz));
      double D = D0;
      auto V = [&](double Dv, const vpColVector &nv) {
        const double rxv = -std::asin(nv[2]), rzv = std::atan2(nv[0], nv[1]);
        return r.value(pb, Dv, vpMath::deg(rxv), vpMath::deg(rzv));
      };
      double vPrev = V(D, n);
      const double v0 = vPrev;
      const double dt = 0.002;
      for (int s = 0; s < 5000; ++s) {
        const vpColVector v = twistAt(pb, 10.0, est, D, n);
        const vpHomogeneousMatrix E = vpExponentialMap::direct(v, dt);
        const vpColVector p({E[0][3], E[1][3], E[2][3]});
        D += vpColVector::dotProd(n, p);
        n = E.getRotationMatrix().t() * n;
        const double vNow = V(D, n);
        ASSERT_LT(vNow, vPrev * (1.0 + 1e-12) + 1e-18) << "V increased at step " << s;
        vPrev = vNow;
      }
      EXPECT_LT(vPrev, 1e-3 * v0);  // 10 s at lambda = 0.8: |e| divided by more than 30
      // the certified rate bounds the decay from above
      EXPECT_LE(vPrev, v0 * std::exp(-r.rate * 5000 * dt) * 1.01 + 1e-15);
    }
    EXPECT_GT(inside, 5);
  }
}

TEST(ProximityCertificate, UnstableLinearisationGetsNoCertificate)
{
  // The paper's errors never destabilise the linearised loop (min Re eig M* > 0 for theta up to
  // 65 deg, see ClassicalGoalSpectrumUnderNormalError), but two swapped cables do: the estimated
  // model puts sensor 1 at 290 deg and sensor 2 at 250 deg (offsets +40, -40, 0).
  const Cert::Region region{{0.10, 0.70}, {-30, 30}, {-30, 30}};
  for (bool classical : {false, true}) {
    Cert::Problem pb = problem(false, classical, 0.0, 40.0);
    pb.alphaOffsetSign = {1.0, -1.0, 0.0};
    Eigen::Vector3d e;
    Eigen::Matrix3d M;
    ASSERT_TRUE(Cert::evaluate(pb, 0.2, 0, 0, 0, 40, 1, 1, e, M));
    const double re = Eigen::ComplexEigenSolver<Eigen::Matrix3d>(M).eigenvalues().real().minCoeff();
    ASSERT_LT(re, 0.0);
    const Cert::Result r = Cert::certify(pb, region);  // refused before any box is evaluated
    EXPECT_EQ(r.outcome, Cert::NOT_LOCALLY_STABLE) << r.message;
    EXPECT_EQ(r.boxesEvaluated, 0);
    EXPECT_EQ(r.c, 0.0);
    EXPECT_NEAR(r.minReEigDesired, re, 1e-12);
    EXPECT_FALSE(r.contains(pb, 0.2001, 0, 0));
  }
}

TEST(ProximityCertificate, ClassicalGoalSpectrumUnderNormalError)
{
  // Case IV's geometry: the spectrum of M* under a normal error theta alone stays in Re > 0, and
  // decreases with theta faster for the classical law (the slow, not unstable, case IV).
  double prevC = 2.0, prevN = 2.0;
  for (double th = 0; th <= 60; th += 5) {
    double re[2];
    for (int classical = 0; classical < 2; ++classical) {
      Eigen::Vector3d e;
      Eigen::Matrix3d M;
      ASSERT_TRUE(Cert::evaluate(problem(false, classical, th), 0.2, 0, 0, th, 0, 1, 1, e, M));
      re[classical] = Eigen::ComplexEigenSolver<Eigen::Matrix3d>(M).eigenvalues().real().minCoeff();
    }
    EXPECT_GT(re[1], 0.0);
    EXPECT_LE(re[1], re[0] + 1e-12) << th;
    EXPECT_LT(re[1], prevC + 1e-12);
    EXPECT_LT(re[0], prevN + 1e-12);
    prevC = re[1];
    prevN = re[0];
  }
}

TEST(ProximityCertificate, ProofThatCannotCloseIsReported)
{
  // One box over the whole region and no subdivision: the proof cannot close at the goal.
  const Cert::Problem pb = problem(false, true, 10.0, 10.0, 1.2);
  Cert::Options opt;
  opt.initialSplits = 1;
  opt.maxDepth = 0;
  const Cert::Result r = Cert::certify(pb, {{0.10, 0.70}, {-35, 35}, {-35, 35}}, opt);
  EXPECT_EQ(r.outcome, Cert::GOAL_NOT_PROVEN) << r.message;
  EXPECT_EQ(r.c, 0.0);
  EXPECT_FALSE(r.contains(pb, 0.2001, 0, 0));
}

TEST(ProximityCertificate, RobustCertificateHoldsAtEveryModelOfTheBox)
{
  // The robust certificate over theta in [0, 20] deg: at sampled models of the box, points of
  // its set keep P M + M^T P > 0.
  Cert::Problem pb = problem(true, false, 0.0);
  pb.errors.theta_deg = {0.0, 20.0};
  const Cert::Region region{{0.12, 0.60}, {-25, 25}, {-25, 25}};
  Cert::Options opt;
  opt.maxBoxes = 50000;
  const Cert::Result r = Cert::certify(pb, region, opt);
  ASSERT_EQ(r.outcome, Cert::CERTIFIED) << r.message;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  int checked = 0;
  for (int k = 0; k < 20000; ++k) {
    const double D = 0.12 + U(rng) * 0.2, rx = -8 + 16 * U(rng), rz = -8 + 16 * U(rng), th = 20 * U(rng);
    if (!r.contains(pb, D, rx, rz)) continue;
    Eigen::Vector3d e;
    Eigen::Matrix3d M;
    ASSERT_TRUE(Cert::evaluate(pb, D, rx, rz, th, 0, 1, 1, e, M));
    EXPECT_GT(minEig(r.P * M + M.transpose() * r.P), 0.0) << D << " " << rx << " " << rz << " theta " << th;
    ++checked;
  }
  EXPECT_GT(checked, 100);
}

TEST(ProximityCertificate, BadInputIsRefused)
{
  const Cert::Problem pb = problem(false, true, 0.0);
  EXPECT_THROW(Cert::certify(pb, {{0.3, 0.1}, {-10, 10}, {-10, 10}}), vpProximityException);
  EXPECT_THROW(Cert::certify(pb, {{0.1, 0.7}, {-10, NAN}, {-10, 10}}), vpProximityException);
  const Cert::Result r = Cert::certify(pb, {{0.3, 0.7}, {-10, 10}, {-10, 10}});  // the goal D* = 0.2 outside
  EXPECT_EQ(r.outcome, Cert::INVALID_PROBLEM);
}
