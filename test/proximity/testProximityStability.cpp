// Stability analysis (section III): closed forms (30)-(38) against the direct products (28)-(29),
// perfect model, exact normal (39), Gershgorin closed forms against the generic analysis.
#include <gtest/gtest.h>

#include <random>

#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityStability.h>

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
  const vpProximityArray line({{0.05, 0.05, vpMath::rad(270.0)}, {0.07, 0.05, vpMath::rad(270.0)},
                               {0.09, 0.05, vpMath::rad(270.0)}});
  const vpProximityModel sing{line, line.desiredReadings(0.2), vec3(0, 1, 0)};
  EXPECT_EQ(code([&] { vpProximityStability::closedLoopNew(good, sing); }), vpProximityException::degenerateGeometry);
  EXPECT_EQ(code([&] { vpMatrix A, B; vpProximityStability::decomposeClassical(good, sing, A, B); }),
            vpProximityException::degenerateGeometry);
  EXPECT_EQ(code([&] { vpProximityStability::analyse(vpMatrix(2, 3)); }), vpProximityException::badDimension);
}
