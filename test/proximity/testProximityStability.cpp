// SPDX-License-Identifier: GPL-2.0-or-later
// Stability analysis (section III): closed forms (30)-(38) against the direct products (28)-(29),
// perfect model, exact normal (39), Gershgorin closed forms against the generic analysis, the
// spectrum of M against an independent solver and against the closed loop's decay rate.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <complex>
#include <cstdio>
#include <limits>
#include <random>

#include <Eigen/Eigenvalues>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneDynamics.h>
#include <visp_proximity/vpProximityStability.h>
#include "vpProximityKernel.h"

#include "vpProxTestUtils.h"

using namespace vpprox_test;

namespace
{
// Rotates n about a random axis orthogonal to it by an angle uniform in [0, maxDeg].
vpColVector tiltNormal(const vpColVector &n, double maxDeg, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  vpColVector a = vpColVector::crossProd(n, vec3(U(rng), U(rng), U(rng)));
  a.normalize();
  const double t = vpMath::rad(maxDeg) * 0.5 * (U(rng) + 1.0);
  vpColVector out = n * std::cos(t) + vpColVector::crossProd(a, n) * std::sin(t);
  return out.normalize();
}

struct Case {
  vpProximityArray trueArray, estArray;
  vpColVector trueDelta, measDelta, n, nh;
};

// True geometry from ray/plane, estimated extrinsics perturbed (10 deg, 20 %), readings with
// +-5 mm uniform noise (section IV), estimated normal tilted by up to maxNormalErrDeg.
Case randomCase(const vpProximityArray &a, std::mt19937 &rng, double maxNormalErrDeg)
{
  std::uniform_real_distribution<double> Un(-0.005, 0.005);
  for (;;) {
    const Config c = randomConfig(a, rng, 30.0);
    Case k{a, a.withExtrinsics(perturb(a.getExtrinsics(), rng)), c.delta, c.delta, c.n,
           tiltNormal(c.n, maxNormalErrDeg, rng)};
    for (unsigned int i = 0; i < k.measDelta.size(); ++i)
      k.measDelta[i] += Un(rng);
    bool ok = true;
    for (unsigned int i = 0; i < a.size(); ++i)
      ok = ok && vpColVector::dotProd(k.nh, k.estArray.getSensor(i).getAxis()) < -0.05;
    if (ok)
      return k;
  }
}

const std::vector<vpProximityArray> &arrays()
{
  static const std::vector<vpProximityArray> a{vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()};
  return a;
}
}  // namespace

TEST(ProximityStability, ClosedFormDecompositionsEqualDirectProducts)
{
  std::mt19937 rng(500);
  for (const auto &a : arrays())
    for (int t = 0; t < 500; ++t) {
      const Case k = randomCase(a, rng, 20.0);
      const vpProximityModel tm{k.trueArray, k.trueDelta, k.n}, em{k.estArray, k.measDelta, k.nh};
      const vpMatrix Mp = vpProximityStability::closedLoopClassical(tm, em);
      const vpMatrix Mn = vpProximityStability::closedLoopNew(tm, em);
      vpMatrix A, B;
      vpProximityStability::decomposeClassical(tm, em, A, B);
      ASSERT_TRUE(nearVp(A + B, Mp, 3, 3, 1e-10, 1e-10 * maxAbs(Mp))) << "case " << t;
      ASSERT_TRUE(nearVp(vpProximityStability::decomposeNew(tm, em), Mn, 3, 3, 1e-10, 1e-10 * maxAbs(Mn)))
          << "case " << t;
      // and the direct products are the ones of (28)-(29) computed from the public matrices
      const vpMatrix L = k.trueArray.interactionMatrix(k.trueDelta, k.n);
      const vpMatrix Lh = k.estArray.interactionMatrix(k.measDelta, k.nh);
      ASSERT_TRUE(nearVp(Mp, L * Lh.pseudoInverse(1e-12), 3, 3, 1e-8, 1e-8 * maxAbs(Mp)));
    }
}

TEST(ProximityStability, PerfectModelGivesIdentity)
{
  std::mt19937 rng(501);
  vpMatrix I;
  I.eye(3);
  for (const auto &a : arrays())
    for (int t = 0; t < 100; ++t) {
      const Config c = randomConfig(a, rng);
      const vpProximityModel m{a, c.delta, c.n};
      EXPECT_TRUE(nearVp(vpProximityStability::closedLoopClassical(m, m), I, 3, 3, 0.0, 1e-12));
      EXPECT_TRUE(nearVp(vpProximityStability::closedLoopNew(m, m), I, 3, 3, 0.0, 1e-12));
      const vpStabilityResult g = vpProximityStability::gershgorinNew(m, m);
      EXPECT_NEAR(g.criterion, 1.0, 1e-12);
      EXPECT_NEAR(g.lambdaMin, 1.0, 1e-12);
    }
}

TEST(ProximityStability, ExactNormalGivesEqualClosedLoops)
{
  // eq. (39): with n^_T = n_T, M_p = M_n and B_p = 0, although extrinsics and readings are wrong.
  std::mt19937 rng(502);
  for (const auto &a : arrays())
    for (int t = 0; t < 200; ++t) {
      const Case k = randomCase(a, rng, 0.0);
      const vpProximityModel tm{k.trueArray, k.trueDelta, k.n}, em{k.estArray, k.measDelta, k.n};
      const vpMatrix Mp = vpProximityStability::closedLoopClassical(tm, em);
      const vpMatrix Mn = vpProximityStability::closedLoopNew(tm, em);
      EXPECT_TRUE(nearVp(Mp, Mn, 3, 3, 1e-12, 1e-12));
      vpMatrix A, B;
      vpProximityStability::decomposeClassical(tm, em, A, B);
      EXPECT_LT(maxAbs(B), 1e-14);
      vpMatrix I;
      I.eye(3);
      EXPECT_GT(maxAbs(Mn - I), 1e-3);  // the model really is wrong
    }
}

TEST(ProximityStability, ClosedFormGershgorinEqualsGeneric)
{
  std::mt19937 rng(503);
  for (const auto &a : arrays())
    for (int t = 0; t < 500; ++t) {
      const Case k = randomCase(a, rng, 20.0);
      const vpProximityModel tm{k.trueArray, k.trueDelta, k.n}, em{k.estArray, k.measDelta, k.nh};
      const vpStabilityResult gp = vpProximityStability::analyse(vpProximityStability::closedLoopClassical(tm, em));
      const vpStabilityResult cp = vpProximityStability::gershgorinClassical(tm, em);
      const vpStabilityResult gn = vpProximityStability::analyse(vpProximityStability::closedLoopNew(tm, em));
      const vpStabilityResult cn = vpProximityStability::gershgorinNew(tm, em);
      const double tol = 1e-10;
      ASSERT_TRUE(nearVp(cp.O, gp.O, 3, 1, tol, tol)) << "case " << t;
      ASSERT_TRUE(nearVp(cp.rho, gp.rho, 3, 1, tol, tol)) << "case " << t;
      ASSERT_NEAR(cp.criterion, gp.criterion, tol * (1 + std::fabs(gp.criterion)));
      ASSERT_TRUE(nearVp(cn.O, gn.O, 3, 1, tol, tol)) << "case " << t;
      ASSERT_TRUE(nearVp(cn.rho, gn.rho, 3, 1, tol, tol)) << "case " << t;
      ASSERT_NEAR(cn.criterion, gn.criterion, tol * (1 + std::fabs(gn.criterion)));
      ASSERT_NEAR(cp.lambdaMin, gp.lambdaMin, 1e-12);
    }
}

TEST(ProximityStability, AnalyseMatchesGenericEigenvaluesAndGershgorinBound)
{
  std::mt19937 rng(504);
  std::uniform_real_distribution<double> U(-2.0, 2.0);
  for (int t = 0; t < 1000; ++t) {
    vpMatrix M(3, 3);
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j)
        M[i][j] = U(rng) + (i == j ? 2.0 : 0.0);
    const vpStabilityResult r = vpProximityStability::analyse(M);
    const vpMatrix S = (M + M.t()) * 0.5;
    const vpColVector ev = vpMatrix(S).eigenValues();  // generic symmetric eigen solver
    ASSERT_NEAR(r.lambdaMin, ev.getMinValue(), 1e-10);
    ASSERT_LE(r.criterion, r.lambdaMin + 1e-12);        // Gershgorin: min(O - rho) <= lambda_m
    ASSERT_TRUE(nearVp(r.Msym, S, 3, 3, 0.0, 1e-15));
  }
}

TEST(ProximityStability, PrintedFormsThatDisagreeWithTheProduct)
{
  // Documents the printed typos of eq. (36) and (38) (see vpProximityStability.cpp): the printed
  // variants, evaluated here, differ from the product while our closed forms match it (above).
  std::mt19937 rng(505);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  int diag_differs = 0, corrected_matches = 0;
  for (int t = 0; t < 50; ++t) {
    const Case k = randomCase(a, rng, 0.0);
    const vpProximityModel tm{k.trueArray, k.trueDelta, k.n}, em{k.estArray, k.measDelta, k.n};
    const vpMatrix Mn = vpProximityStability::closedLoopNew(tm, em);
    // reduced models through the public interaction matrices: row i = [beta_i n, m_i x n]
    const vpMatrix L = k.trueArray.interactionMatrix(k.trueDelta, k.n);
    const vpMatrix Lh = k.estArray.interactionMatrix(k.measDelta, k.n);
    // beta_i = L(i,0..2).n ; the printed n_l_i uses beta^_i instead of beta_i in the first term,
    // i.e. differs from the product by (beta^_i - beta_i) n.(h_{i+} x h_{i-}) / l^ = (beta^_i - beta_i) L^-(0..2, i).n
    vpMatrix Lm = Lh.pseudoInverse(1e-12);  // columns' top blocks along n carry n.(h_{i+} x h_{i-})/l^
    for (unsigned int i = 0; i < 3; ++i) {
      const double beta = L[i][0] * k.n[0] + L[i][1] * k.n[1] + L[i][2] * k.n[2];
      const double betah = Lh[i][0] * k.n[0] + Lh[i][1] * k.n[1] + Lh[i][2] * k.n[2];
      const double top_n = Lm[0][i] * k.n[0] + Lm[1][i] * k.n[1] + Lm[2][i] * k.n[2];
      const double printed = Mn[i][i] + (betah - beta) * top_n;
      if (std::fabs(printed - Mn[i][i]) > 1e-3)
        ++diag_differs;
    }
    // eq. (38) printed: beta^_k multiplies n.(h_k x (eps-_i - eps-_j)) as well; its value differs
    // from a_ij + a_ji by (beta^_k - 1) n.(h_k x (eps-_i - eps-_j)) / l^, nonzero generically.
    const vpStabilityResult cn = vpProximityStability::gershgorinNew(tm, em);
    const vpStabilityResult gn = vpProximityStability::analyse(Mn);
    if (std::fabs(cn.rho[0] - gn.rho[0]) < 1e-10)
      ++corrected_matches;  // our corrected eq. (38) reproduces the generic radius
  }
  EXPECT_GT(diag_differs, 25);
  EXPECT_EQ(corrected_matches, 50);
}

TEST(ProximityStability, DegenerateModelsThrow)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const vpColVector d = a.desiredReadings(0.2);
  const vpProximityModel good{a, d, vec3(0, 1, 0)};
  const vpProximityModel badN{a, d, vec3(0, 0.5, 0)}, away{a, d, vec3(0, -1, 0)}, badSize{a, vpColVector(4, 0.1),
                                                                                            vec3(0, 1, 0)};
  auto code = [](auto f) {
    try {
      f();
    } catch (const vpProximityException &e) {
      return e.getCode();
    }
    return -1;
  };
  EXPECT_EQ(code([&] { vpProximityStability::closedLoopNew(good, badN); }), vpProximityException::invalidNormal);
  EXPECT_EQ(code([&] { vpProximityStability::closedLoopClassical(away, good); }),
            vpProximityException::sensorNotFacing);
  EXPECT_EQ(code([&] { vpProximityStability::gershgorinNew(good, badSize); }), vpProximityException::badDimension);
  // the rays of convergingArray() meet on the plane y = -0.2: every hit is the same point, l = 0
  const vpProximityArray conv = convergingArray();
  const vpProximityModel sing{conv, conv.measure(convergingPlane()), vec3(0, 1, 0)};
  EXPECT_EQ(code([&] { vpProximityStability::closedLoopNew(good, sing); }), vpProximityException::degenerateGeometry);
  EXPECT_EQ(code([&] { vpMatrix A, B; vpProximityStability::decomposeClassical(good, sing, A, B); }),
            vpProximityException::degenerateGeometry);
  EXPECT_EQ(code([&] { vpProximityStability::analyse(vpMatrix(2, 3)); }), vpProximityException::badDimension);
}

// ---------------------------------------------------------------- the one stability call
namespace
{
namespace K = vpProximityKernel;

// The criterion as src/casestudy/vpClosedLoop.cpp computed it before evaluate() existed (step 4):
// true reduced model, the eq. (21) test, true L_e, M = L_e times the task's inverse, gershgorin.
bool runnersCriterion(const vpProximityArray &trueArray, const vpColVector &deltaTrue, const vpColVector &nT,
                      const vpServoProximity &task, K::Gershgorin &gersh, K::Mat3 &Mout)
{
  K::VecN deltaTrueK(static_cast<Eigen::Index>(deltaTrue.size()));
  for (unsigned int i = 0; i < deltaTrue.size(); ++i)
    deltaTrueK[i] = deltaTrue[i];
  const K::Vec3 nTk(nT[0], nT[1], nT[2]);
  K::Reduced trueReduced;
  if (K::reduce(trueArray.geometry(), deltaTrueK, nTk, trueReduced) != K::Status::Ok)
    return false;
  double lScale = 0.0;
  const double lTrue = K::lValue(trueReduced, &lScale);
  if (!(std::fabs(lTrue) >= K::kMinRelativeL * lScale) || !(lScale > 0.0))
    return false;
  K::Mat36 Ltrue;
  K::interaction(trueReduced, Ltrue);
  const K::Mat3 M = Ltrue * task.inverse();
  K::gershgorin(M, gersh);
  Mout = M;
  return true;
}
}  // namespace

TEST(ProximityStability, EvaluateGivesTheRunnersCriterionBitForBit)
{
  std::mt19937 rng(520);
  for (const vpProximityArray &a : arrays())
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE})
      for (int t = 0; t < 300; ++t) {
        const Case k = randomCase(a, rng, 30.0);
        vpServoProximity task(k.estArray);
        task.setLambda(0.8);
        task.setControlLaw(law);
        task.setDesiredReadings(a.desiredReadings(0.2));
        task.computeControlLaw(k.measDelta, k.nh);
        K::Gershgorin ref;
        K::Mat3 Mref;
        ASSERT_TRUE(runnersCriterion(k.trueArray, k.trueDelta, k.n, task, ref, Mref));

        vpProximityStabilityWorkspace ws;
        ASSERT_EQ(vpProximityStability::evaluate(k.trueArray, k.trueDelta, k.n, task, ws), vpProximityStability::OK);
        EXPECT_EQ(ws.status, vpProximityStability::OK);
        EXPECT_EQ(ws.criterion(), ref.criterion) << "config " << t;  // the same bits
        EXPECT_EQ(ws.lambdaMin(), ref.lambdaMin) << "config " << t;
        EXPECT_TRUE(ws.M == Mref);

        // the variant that computes the estimated inverse itself: the bits of the task's inverse()
        vpProximityStabilityWorkspace ws2;
        ASSERT_EQ(vpProximityStability::evaluate(k.trueArray, k.estArray, k.trueDelta, k.n, k.measDelta, k.nh, law, ws2),
                  vpProximityStability::OK);
        EXPECT_EQ(ws2.criterion(), ref.criterion) << "config " << t;
        EXPECT_EQ(ws2.lambdaMin(), ref.lambdaMin) << "config " << t;
        EXPECT_TRUE(ws2.Lminus == task.step().Lminus);
        EXPECT_TRUE(ws2.Lplus == task.step().Lplus);

        // and the analysis of the same M by the throwing API (eq. (28)/(29) and analyse)
        const vpProximityModel truth{k.trueArray, k.trueDelta, k.n}, est{k.estArray, k.measDelta, k.nh};
        const vpMatrix Mp = law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE
                                ? vpProximityStability::closedLoopClassical(truth, est)
                                : vpProximityStability::closedLoopNew(truth, est);
        const vpStabilityResult r = vpProximityStability::analyse(Mp);
        EXPECT_NEAR(r.criterion, ws.criterion(), 1e-12);
        EXPECT_NEAR(r.lambdaMin, ws.lambdaMin(), 1e-12);
      }
}

TEST(ProximityStability, EvaluateStatuses)
{
  const vpProximityArray good = vpProximityArray::paperMinimal();
  const vpColVector d = good.desiredReadings(0.2), n = vec3(0, 1, 0);
  vpServoProximity task(good);
  task.setDesiredDistance(0.2);
  task.computeControlLaw(d, n);
  vpProximityStabilityWorkspace ws;
  using S = vpProximityStability;
  EXPECT_EQ(S::evaluate(good, d, n, task, ws), S::OK);
  EXPECT_NEAR(ws.criterion(), 1.0, 1e-12);  // perfect model: M = I
  // true L_e singular: the converging rays on the plane through their common point
  const vpProximityArray conv = convergingArray();
  const vpColVector dc = conv.measure(convergingPlane());
  EXPECT_EQ(S::evaluate(conv, dc, n, task, ws), S::TRUE_SINGULAR);
  EXPECT_LT(std::fabs(ws.lTrue), K::kMinRelativeL * ws.lTrueScale);
  EXPECT_EQ(S::evaluate(good, conv, d, n, dc, n, vpServoProximity::NEW_GENERALIZED_INVERSE, ws), S::ESTIMATED_SINGULAR);
  // not facing, invalid normal, non-finite, dimensions
  EXPECT_EQ(S::evaluate(good, d, vec3(0, -1, 0), task, ws), S::TRUE_NOT_FACING);
  EXPECT_EQ(ws.badSensor, 0);
  EXPECT_EQ(S::evaluate(good, good, d, n, d, vec3(1, 0, 0), vpServoProximity::NEW_GENERALIZED_INVERSE, ws),
            S::ESTIMATED_NOT_FACING);
  EXPECT_EQ(S::evaluate(good, d, vec3(0, 2, 0), task, ws), S::TRUE_INVALID_NORMAL);
  EXPECT_EQ(S::evaluate(good, good, d, n, d, vec3(0, 0.5, 0), vpServoProximity::CLASSICAL_PSEUDO_INVERSE, ws),
            S::ESTIMATED_INVALID_NORMAL);
  vpColVector dn = d;
  dn[2] = std::nan("");
  EXPECT_EQ(S::evaluate(good, dn, n, task, ws), S::NON_FINITE);
  EXPECT_EQ(ws.badSensor, 2);
  vpProximity::Mat63 inf = task.inverse();
  inf(0, 0) = std::numeric_limits<double>::infinity();
  EXPECT_EQ(S::evaluate(good, d, n, inf, ws), S::NON_FINITE);
  EXPECT_EQ(S::evaluate(good, vpColVector(4, 0.1), n, task, ws), S::BAD_DIMENSION);
  EXPECT_EQ(ws.status, S::BAD_DIMENSION);
  EXPECT_STRNE(S::toString(S::TRUE_SINGULAR), S::toString(S::ESTIMATED_SINGULAR));
}

TEST(ProximityStability, DecompositionsEqualProductsOnNonRingLayouts)
{
  // eq. (30)-(38) (as corrected at the top of vpProximityStability.cpp) against the products of
  // eq. (28)-(29), on layouts that are not rings: the closed forms do not assume rings.
  std::mt19937 rng(530);
  std::vector<std::vector<vpThinFieldSensor>> layouts{plateSensors(), prototypeSensors()};
  for (int k = 0; k < 4; ++k)
    layouts.push_back(randomLayout(4 + static_cast<unsigned int>(k), rng));
  for (const auto &sensors : layouts) {
    const vpMatrix C = sensors.size() == 4 ? vpProximityArray::redundantC() : randomC(static_cast<unsigned int>(sensors.size()), rng);
    const vpProximityArray a(sensors, C);
    for (int t = 0; t < 20; ++t) {
      const Config c = randomConfig(a, rng, 30.0);
      const vpProximityArray est = a.withSensors(perturbSensors(sensors, rng));
      const vpColVector nh = tiltNormal(c.n, 10.0, rng);
      bool facing = true;
      for (const vpThinFieldSensor &s : est.getSensors())
        facing = facing && vpColVector::dotProd(nh, s.getAxis()) < -0.05;
      if (!facing)
        continue;
      const vpProximityModel truth{a, c.delta, c.n}, model{est, c.delta, nh};
      const vpMatrix Mp = vpProximityStability::closedLoopClassical(truth, model);
      const vpMatrix Mn = vpProximityStability::closedLoopNew(truth, model);
      vpMatrix A, B;
      vpProximityStability::decomposeClassical(truth, model, A, B);
      EXPECT_TRUE(nearVp(A + B, Mp, 3, 3, 1e-9, 1e-9)) << "N = " << a.size();
      EXPECT_TRUE(nearVp(vpProximityStability::decomposeNew(truth, model), Mn, 3, 3, 1e-9, 1e-9));
      EXPECT_NEAR(vpProximityStability::gershgorinClassical(truth, model).criterion,
                  vpProximityStability::analyse(Mp).criterion, 1e-9);
      EXPECT_NEAR(vpProximityStability::gershgorinNew(truth, model).criterion,
                  vpProximityStability::analyse(Mn).criterion, 1e-9);
    }
  }
}

TEST(ProximityStability, ModelOwnsItsArray)
{
  // A model built from a temporary array stays valid (the array is held by value; copies share
  // the immutable description). Under AddressSanitizer a dangling reference would be reported.
  const vpColVector n = vec3(0, 1, 0);
  const vpProximityModel truth{vpProximityArray::paperRedundant(), vpProximityArray::paperRedundant().desiredReadings(0.2), n};
  const vpProximityModel est{vpProximityArray::paperRedundant(), truth.delta, n};
  const vpMatrix M = vpProximityStability::closedLoopNew(truth, est);
  vpMatrix I3;
  I3.eye(3);
  EXPECT_TRUE(nearVp(M, I3, 3, 3, 0.0, 1e-12));
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const vpProximityArray b = a;
  EXPECT_EQ(&a.geometry(), &b.geometry());  // shared, not copied
}

// ---------------------------------------------------------------- the spectrum of M
namespace
{
// The eigenvalues of M by an independent route: Eigen's ComplexEigenSolver (complex Schur form
// of M as a complex matrix), not the real Schur iteration of EigenSolver behind spectrum().
std::array<std::complex<double>, 3> complexSchurEigenvalues(const vpProximity::Mat3 &M)
{
  Eigen::ComplexEigenSolver<Eigen::Matrix3cd> es(M.cast<std::complex<double>>(), false);
  std::array<std::complex<double>, 3> out;
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = es.eigenvalues()(i);
  return out;
}

// max over ours of the distance to the nearest unused eigenvalue of \p ref (a matching).
double matchDistance(const std::array<std::complex<double>, 3> &ours, std::array<std::complex<double>, 3> ref)
{
  double worst = 0.0;
  for (const std::complex<double> &z : ours) {
    std::size_t best = 0;
    for (std::size_t j = 1; j < ref.size(); ++j)
      if (std::abs(ref[j] - z) < std::abs(ref[best] - z)) best = j;
    worst = std::max(worst, std::abs(ref[best] - z));
    ref[best] = {1e300, 1e300};
  }
  return worst;
}

vpMatrix toVpM(const vpProximity::Mat3 &m)
{
  vpMatrix out(3, 3);
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j) out[i][j] = m(static_cast<int>(i), static_cast<int>(j));
  return out;
}
}  // namespace

TEST(ProximityStability, SpectrumAgreesWithAnIndependentSolverAndVieta)
{
  std::mt19937 rng(510);
  std::normal_distribution<double> G(0.0, 1.0);
  int complexPairs = 0, realTriples = 0;
  for (int t = 0; t < 2000; ++t) {
    vpProximity::Mat3 M;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) M(i, j) = G(rng);
    const vpStabilityResult r = vpProximityStability::analyse(toVpM(M));
    const double scale = M.norm();
    // the independent solver
    ASSERT_LT(matchDistance(r.eigenvalues, complexSchurEigenvalues(M)), 1e-12 * scale) << "trial " << t;
    // Vieta: trace, sum of the principal 2x2 minors, determinant
    const std::complex<double> l0 = r.eigenvalues[0], l1 = r.eigenvalues[1], l2 = r.eigenvalues[2];
    const double c2 = M(0, 0) * M(1, 1) - M(0, 1) * M(1, 0) + M(0, 0) * M(2, 2) - M(0, 2) * M(2, 0) + M(1, 1) * M(2, 2) -
                      M(1, 2) * M(2, 1);
    ASSERT_LT(std::abs(l0 + l1 + l2 - M.trace()), 1e-12 * scale);
    ASSERT_LT(std::abs(l0 * l1 + l0 * l2 + l1 * l2 - c2), 1e-12 * scale * scale);
    ASSERT_LT(std::abs(l0 * l1 * l2 - M.determinant()), 1e-12 * scale * scale * scale);
    // sorted by real part, a complex pair conjugate with the negative imaginary part first
    ASSERT_LE(l0.real(), l1.real());
    ASSERT_LE(l1.real(), l2.real());
    ASSERT_EQ(r.minReEig, l0.real());
    if (l0.imag() != 0.0 || l1.imag() != 0.0 || l2.imag() != 0.0) {
      ++complexPairs;
      // exactly one conjugate pair, adjacent once sorted
      const int k = l0.imag() != 0.0 ? 0 : 1;
      ASSERT_EQ(r.eigenvalues[k], std::conj(r.eigenvalues[k + 1])) << "trial " << t;
      ASSERT_LT(r.eigenvalues[k].imag(), 0.0);
    } else {
      ++realTriples;
    }
  }
  // both kinds were exercised (about half of random 3x3 Gaussian matrices have a complex pair)
  EXPECT_GT(complexPairs, 200);
  EXPECT_GT(realTriples, 200);
}

TEST(ProximityStability, SpectrumOfKnownMatrices)
{
  // a rotation block: a +- i b and c
  vpProximity::Mat3 M;
  M << 0.3, -2.0, 0.0, 2.0, 0.3, 0.0, 0.0, 0.0, 1.5;
  vpStabilityResult r = vpProximityStability::analyse(toVpM(M));
  EXPECT_NEAR(r.eigenvalues[0].real(), 0.3, 1e-14);
  EXPECT_NEAR(r.eigenvalues[0].imag(), -2.0, 1e-14);
  EXPECT_NEAR(r.eigenvalues[1].imag(), 2.0, 1e-14);
  EXPECT_NEAR(r.eigenvalues[2].real(), 1.5, 1e-14);
  EXPECT_NEAR(r.minReEig, 0.3, 1e-14);
  // a triple eigenvalue of a normal matrix keeps full accuracy (the characteristic polynomial's
  // roots would be off by ~eps^(1/3) ~ 6e-6): M = Q diag(2, 2, 2) Q^T rounded
  const Eigen::Matrix3d Q = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  M = Q * (2.0 * vpProximity::Mat3::Identity()) * Q.transpose();
  r = vpProximityStability::analyse(toVpM(M));
  for (const auto &z : r.eigenvalues) EXPECT_LT(std::abs(z - 2.0), 1e-14);
  // a negative real part: the unstable case
  M << -0.2, 1.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 3.0;
  EXPECT_NEAR(vpProximityStability::analyse(toVpM(M)).minReEig, -0.2, 1e-15);
}

TEST(ProximityStability, EvaluateGivesTheSpectrumOfItsM)
{
  std::mt19937 rng(511);
  for (const auto &a : arrays())
    for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE})
      for (int t = 0; t < 200; ++t) {
        const Case k = randomCase(a, rng, 20.0);
        vpProximityStabilityWorkspace ws;
        ASSERT_EQ(vpProximityStability::evaluate(k.trueArray, k.estArray, k.trueDelta, k.n, k.measDelta, k.nh, law, ws),
                  vpProximityStability::OK);
        const auto ref = complexSchurEigenvalues(ws.M);
        ASSERT_LT(matchDistance(ws.eigenvalues(), ref), 1e-12 * ws.M.norm());
        ASSERT_EQ(ws.minReEig(), ws.eigenvalues()[0].real());
        // and the vpMatrix analysis of the same M gives the same numbers
        const vpStabilityResult r = vpProximityStability::analyse(toVpM(ws.M));
        ASSERT_EQ(r.minReEig, ws.minReEig());
      }
  // the perfect model at any pose: M = I (eq. (39)), eigenvalues 1
  for (const auto &a : arrays()) {
    const Config c = randomConfig(a, rng, 30.0);
    vpProximityStabilityWorkspace ws;
    ASSERT_EQ(vpProximityStability::evaluate(a, a, c.delta, c.n, c.delta, c.n, vpServoProximity::NEW_GENERALIZED_INVERSE, ws),
              vpProximityStability::OK);
    for (const auto &z : ws.eigenvalues()) EXPECT_LT(std::abs(z - 1.0), 1e-12);
  }
}

/* The closed loop's measured decay rate near the goal against lambda min Re(eig M*).
   Minimal array with the extrinsic errors of Table II (alpha +-10 deg, r and d x 1.2), exact
   normal, noise-free readings, T = 0.01 s, lambda = 0.8, the reduced plane dynamics (equal to the
   kinematic plant, test_casestudy_dynamics). The start is e(0) = eps w, w the eigenvector of M* of
   its smallest (real) eigenvalue mu, so the slowest mode is the whole error from the start; the
   readings are those of the plane through the three hit points m_i = S_i + (delta*_i + eps w_i) n_Si.
   Linearised, the sampled loop is e_{k+1} = (I - lambda T M*) e_k exactly (the held twist moves the
   plane exactly; L_e varies along the step only to second order in e), so |e| decays at the
   discrete rate r_d = -ln(1 - lambda T mu) / T, which differs from the continuous rate lambda mu by
   lambda T mu / 2 (relative, ~0.4 % here). What remains is second order: the relative size of the
   nonlinear terms is about |e| / D* <= 1e-4 / 0.2, hence a tolerance of 1e-3 relative on r_d, and
   lambda T mu / 2 + 1e-3 on lambda mu. The slope is the least-squares slope of log|e| over
   t in [1, 10] s. */
TEST(ProximityStability, DecayRateNearTheGoalIsLambdaMinReEig)
{
  const vpProximityArray trueArray = vpProximityArray::paperMinimal();
  std::vector<vpRingExtrinsics> est = trueArray.getExtrinsics();
  const double dAlpha[3] = {10.0, 10.0, -10.0};
  for (int i = 0; i < 3; ++i) {
    est[static_cast<std::size_t>(i)].alpha += vpMath::rad(dAlpha[i]);
    est[static_cast<std::size_t>(i)].r *= 1.2;
    est[static_cast<std::size_t>(i)].d *= 1.2;
  }
  const vpProximityArray estArray = trueArray.withExtrinsics(est);
  const vpColVector deltaStar = trueArray.desiredReadings(0.2);
  const vpColVector nStar = vec3(0.0, 1.0, 0.0);
  const double lambda = 0.8, T = 0.01, eps = 1e-4;
  int tested = 0;
  for (double thetaDeg : {0.0, 10.0, 27.0})
  for (auto law : {vpServoProximity::CLASSICAL_PSEUDO_INVERSE, vpServoProximity::NEW_GENERALIZED_INVERSE}) {
    // n^ = R_z(theta) n (ROTATED_TRUE); at theta = 0 both laws have the same M (eq. (39))
    const double th = vpMath::rad(thetaDeg);
    const vpColVector nHatStar = vec3(-std::sin(th), std::cos(th), 0.0);
    vpProximityStabilityWorkspace ws;
    ASSERT_EQ(vpProximityStability::evaluate(trueArray, estArray, deltaStar, nStar, deltaStar, nHatStar, law, ws),
              vpProximityStability::OK);
    Eigen::EigenSolver<vpProximity::Mat3> es(ws.M);
    int slow = 0;
    for (int i = 1; i < 3; ++i)
      if (es.eigenvalues()(i).real() < es.eigenvalues()(slow).real()) slow = i;
    const std::complex<double> mu = es.eigenvalues()(slow);
    SCOPED_TRACE(std::string("law ") + (law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE ? "classical" : "new") +
                 ", theta " + std::to_string(thetaDeg) + " deg, min Re eig M* = " + std::to_string(mu.real()));
    if (mu.imag() != 0.0) continue;  // the slowest mode must be a real one for a clean exponential
    ASSERT_NEAR(mu.real(), ws.minReEig(), 1e-12);
    ASSERT_GT(mu.real(), 0.0);
    const vpProximity::Vec3 w = es.eigenvectors().col(slow).real().normalized();
    // the plane through the three hit points of delta* + eps w
    vpColVector m[3];
    for (unsigned int i = 0; i < 3; ++i) {
      const vpThinFieldSensor &s = trueArray.getSensor(i);
      m[i] = s.getOrigin() + (deltaStar[i] + eps * w(static_cast<int>(i))) * s.getAxis();
    }
    vpColVector n = vpColVector::crossProd(m[1] - m[0], m[2] - m[0]).normalize();
    if (vpColVector::dotProd(n, trueArray.getSensor(0).getAxis()) > 0) n = -n;
    const vpPlane plane(n[0], n[1], n[2], -vpColVector::dotProd(n, m[0]));

    vpProximityPlaneDynamicsSettings s(trueArray, estArray);
    s.law = law;
    s.lambda = lambda;
    s.period = T;
    s.duration = 10.0;
    s.deltaStar = deltaStar;
    s.theta = th;
    const vpProximityPlaneDynamics dyn(s);
    std::vector<double> ts, logs;
    dyn.simulate(plane, [&](const vpProximityPlaneStep &st) {
      if (st.t == 0.0) {
        EXPECT_LT((st.e - eps * w).norm(), 1e-12);
      }
      if (st.t >= 1.0 - 1e-9) {
        ts.push_back(st.t);
        logs.push_back(std::log(st.e.norm()));
      }
    });
    ASSERT_GT(ts.size(), 800u);
    double mt = 0, ml = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      mt += ts[i];
      ml += logs[i];
    }
    mt /= ts.size();
    ml /= ts.size();
    double num = 0, den = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      num += (ts[i] - mt) * (logs[i] - ml);
      den += (ts[i] - mt) * (ts[i] - mt);
    }
    const double measured = -num / den;
    const double discrete = -std::log(1.0 - lambda * T * mu.real()) / T, continuous = lambda * mu.real();
    std::printf("[ measured ] %s law, theta %g deg: eig M* = %.6g, %.6g, %.6g; decay rate %.6g 1/s, discrete "
                "prediction %.6g, lambda min Re %.6g\n",
                law == vpServoProximity::CLASSICAL_PSEUDO_INVERSE ? "classical" : "new", thetaDeg, es.eigenvalues()(0).real(),
                es.eigenvalues()(1).real(), es.eigenvalues()(2).real(), measured, discrete, continuous);
    EXPECT_NEAR(measured, discrete, 1e-3 * discrete);
    EXPECT_NEAR(measured, continuous, (lambda * T * mu.real() / 2 + 1e-3) * continuous);
    ++tested;
  }
  EXPECT_GE(tested, 3) << "too few (law, theta) with a real slowest eigenvalue at the goal in this configuration";
}
