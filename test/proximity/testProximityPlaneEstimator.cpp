// SPDX-License-Identifier: GPL-2.0-or-later
// vpProximityPlaneEstimator: exact on noise-free readings (paper arrays, other ring arrays, sensors
// off the rings), orientation and sign of D against vpPlane / vpProximityArray::measure, bias and
// spread under the paper's U[-a, a] noise against error propagation (Jacobian and Hessian by
// central differences), the degenerate inputs, and no heap allocation in estimate().
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <visp3/core/vpMath.h>

#include <visp_proximity/vpProximityArray.h>
#include <visp_proximity/vpProximityException.h>
#include <visp_proximity/vpProximityPlaneEstimator.h>

#include "vpProxTestUtils.h"
#include "vpTestCompare.h"

#include "vpTestMallocCounter.h"  // g_allocs, VPPROX_REQUIRE_MALLOC_HOOK

using namespace vpprox_test;
using Est = vpProximityPlaneEstimator;

namespace
{

vpColVector normalOf(const vpPlane &p) { return vec3(p.getA(), p.getB(), p.getC()); }

double angleBetween(const vpColVector &a, const vpColVector &b)
{
  return std::atan2(vpColVector::crossProd(a, b).frobeniusNorm(), vpColVector::dotProd(a, b));
}

// The fit equals the plane the readings were taken on (normal toward the sensors), to tol.
::testing::AssertionResult fitsPlane(const vpProximityPlaneFit &fit, const vpPlane &plane, unsigned int n, double tol)
{
  ::testing::AssertionResult r = nearVp(fit.normal, normalOf(plane), 3, 1, 0.0, tol);
  if (!r)
    return ::testing::AssertionFailure() << "normal " << r.message();
  if (!(std::fabs(fit.distance - plane.getD()) <= tol))
    return ::testing::AssertionFailure() << "distance " << fit.distance << " vs " << plane.getD();
  if (!(fit.residual <= tol))
    return ::testing::AssertionFailure() << "residual " << fit.residual << " > " << tol;
  if (fit.nPoints != n)
    return ::testing::AssertionFailure() << "nPoints " << fit.nPoints << " vs " << n;
  return ::testing::AssertionSuccess();
}

// Both forms of estimate() on noise-free readings of \p trials random planes every sensor faces.
void checkExactOnArray(const vpProximityArray &array, std::mt19937 &rng, int trials)
{
  const Est est(array);
  vpProximityPlaneFit fit;
  for (int t = 0; t < trials; ++t) {
    const Config c = randomConfig(array, rng);
    ASSERT_EQ(est.estimate(c.delta, fit), Est::OK) << "trial " << t;
    ASSERT_TRUE(fitsPlane(fit, c.plane, array.size(), 1e-12)) << "N = " << array.size() << ", trial " << t;
    const vpProximityPlaneFit fit2 = est.estimate(c.delta);
    ASSERT_TRUE(nearVp(fit2.normal, fit.normal, 3, 1, 0.0, 0.0)) << "throwing and non-throwing forms differ";
    ASSERT_EQ(fit2.distance, fit.distance);
    ASSERT_EQ(fit2.residual, fit.residual);
  }
}

// Sensors off the rings: origins in a 20 cm box, axes within 30 deg of -y_E (with z components).
std::vector<vpThinFieldSensor> randomSensors(unsigned int n, std::mt19937 &rng)
{
  std::uniform_real_distribution<double> Ub(-0.1, 0.1);
  std::vector<vpThinFieldSensor> s;
  for (unsigned int i = 0; i < n; ++i) {
    const vpColVector a = randomNormal(rng, 30.0) * -1.0;
    s.emplace_back(vec3(Ub(rng), Ub(rng), Ub(rng)), a);
  }
  return s;
}

// A plane within 30 deg of n = (0,1,0) (so n . n_Si <= cos 120 deg = -0.5), every origin 0.1 to 0.5 m
// on its positive side; readings by vpThinFieldSensor::measure.
vpPlane planeFacing(const std::vector<vpThinFieldSensor> &s, std::mt19937 &rng, vpColVector &delta)
{
  std::uniform_real_distribution<double> Ud(0.1, 0.5);
  const vpColVector n = randomNormal(rng, 30.0);
  double minDot = 1e9;
  for (const auto &x : s)
    minDot = std::min(minDot, vpColVector::dotProd(n, x.getOrigin()));
  const vpPlane p(n[0], n[1], n[2], Ud(rng) - minDot);
  delta.resize(static_cast<unsigned int>(s.size()));
  for (unsigned int i = 0; i < s.size(); ++i)
    delta[i] = *s[i].measure(p);
  return p;
}

// The normal estimated from readings delta (OK required).
vpColVector normalAt(const Est &est, const vpColVector &delta)
{
  vpProximityPlaneFit fit;
  const Est::Status st = est.estimate(delta, fit);
  if (st != Est::OK)
    throw std::runtime_error(std::string("estimate failed: ") + Est::toString(st));
  return fit.normal;
}

// Orthonormal frame R = [t1 t2 n] (columns): t1, t2 span the plane tangent to the unit sphere at n.
vpMatrix tangentFrame(const vpColVector &n)
{
  const vpColVector e = std::fabs(n[0]) < 0.9 ? vec3(1, 0, 0) : vec3(0, 1, 0);
  const vpColVector t1 = vpColVector::crossProd(n, e).normalize();
  const vpColVector t2 = vpColVector::crossProd(n, t1);
  vpMatrix R(3, 3);
  for (unsigned int i = 0; i < 3; ++i) {
    R[i][0] = t1[i];
    R[i][1] = t2[i];
    R[i][2] = n[i];
  }
  return R;
}

// Monte-Carlo statistics of the estimated normal under i.i.d. U[-a, a] noise on the readings,
// with nhat - n expressed in the frame R = [t1 t2 n] of tangentFrame(n).
struct NoiseStats {
  int M{0};
  vpColVector mean = vpColVector(3, 0.0);   //!< mean of R^T (nhat - n)
  vpMatrix cov = vpMatrix(3, 3, 0.0);       //!< sample covariance of R^T nhat
  vpMatrix covSE = vpMatrix(3, 3, 0.0);     //!< Monte-Carlo standard error of each entry of cov
  vpColVector meanSE = vpColVector(3, 0.0);  //!< Monte-Carlo standard error of each entry of mean
  double meanAngle{0.0};     //!< E[theta], theta = angle(nhat, n)
  double meanAngleLin{0.0};  //!< E[|J eps|] on the same draws (first-order angle)
  double msAngle{0.0};       //!< E[theta^2]
  double msAngleSE{0.0};
};

NoiseStats monteCarlo(const Est &est, const vpColVector &delta, const vpColVector &n, const vpMatrix &J, double a,
                      int M, unsigned int seed)
{
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-a, a);
  const unsigned int N = delta.size();
  const vpMatrix Rt = tangentFrame(n).t();
  std::vector<vpColVector> x(static_cast<std::size_t>(M));
  std::vector<double> th2(static_cast<std::size_t>(M));
  NoiseStats s;
  s.M = M;
  vpColVector d(N), eps(N);
  for (int k = 0; k < M; ++k) {
    for (unsigned int i = 0; i < N; ++i) {
      eps[i] = U(rng);
      d[i] = delta[i] + eps[i];
    }
    const vpColVector nh = normalAt(est, d);
    x[static_cast<std::size_t>(k)] = Rt * (nh - n);
    const double th = angleBetween(nh, n);
    th2[static_cast<std::size_t>(k)] = th * th;
    s.mean += x[static_cast<std::size_t>(k)];
    s.meanAngle += th;
    s.meanAngleLin += (J * eps).frobeniusNorm();
    s.msAngle += th * th;
  }
  s.mean /= M;
  s.meanAngle /= M;
  s.meanAngleLin /= M;
  s.msAngle /= M;
  vpMatrix m2(3, 3, 0.0);
  double v2 = 0.0;
  for (int k = 0; k < M; ++k) {
    const vpColVector y = x[static_cast<std::size_t>(k)] - s.mean;
    for (unsigned int i = 0; i < 3; ++i)
      for (unsigned int j = 0; j < 3; ++j) {
        const double p = y[i] * y[j];
        s.cov[i][j] += p;
        m2[i][j] += p * p;
      }
    v2 += (th2[static_cast<std::size_t>(k)] - s.msAngle) * (th2[static_cast<std::size_t>(k)] - s.msAngle);
  }
  for (unsigned int i = 0; i < 3; ++i) {
    for (unsigned int j = 0; j < 3; ++j) {
      s.cov[i][j] /= (M - 1);
      // SE of a mean of M samples of y_i y_j: sqrt(Var(y_i y_j) / M).
      const double var = m2[i][j] / M - s.cov[i][j] * s.cov[i][j];
      s.covSE[i][j] = std::sqrt(std::max(var, 0.0) / M);
    }
    s.meanSE[i] = std::sqrt(s.cov[i][i] / M);
  }
  s.msAngleSE = std::sqrt(v2 / (M - 1) / M);
  return s;
}

// Jacobian d nhat / d delta (3xN) by central differences.
vpMatrix jacobian(const Est &est, const vpColVector &delta, double h)
{
  vpMatrix J(3, delta.size());
  for (unsigned int j = 0; j < delta.size(); ++j) {
    vpColVector dp = delta, dm = delta;
    dp[j] += h;
    dm[j] -= h;
    const vpColVector g = (normalAt(est, dp) - normalAt(est, dm)) / (2.0 * h);
    for (unsigned int i = 0; i < 3; ++i)
      J[i][j] = g[i];
  }
  return J;
}

// Second-order bias of nhat for independent readings of variance s2: (s2 / 2) sum_j d2 nhat / d delta_j^2.
vpColVector secondOrderBias(const Est &est, const vpColVector &delta, double s2, double h)
{
  vpColVector b(3, 0.0);
  const vpColVector n0 = normalAt(est, delta);
  for (unsigned int j = 0; j < delta.size(); ++j) {
    vpColVector dp = delta, dm = delta;
    dp[j] += h;
    dm[j] -= h;
    b += (normalAt(est, dp) - 2.0 * n0 + normalAt(est, dm)) / (h * h);
  }
  return b * (0.5 * s2);
}

// Sample statistics (frame [t1 t2 n]) against a predicted covariance Cpred and bias biasPred (F_E):
// the tangent 2x2 block of the covariance, E[theta^2] = tr(Cpred) and the three components of the
// bias, each within k Monte-Carlo standard errors. The (n, n) entry and the (t, n) entries are not
// compared: first order gives 0 for them (nhat stays unit), they are of order theta^4 and theta^3.
::testing::AssertionResult agrees(const NoiseStats &s, const vpMatrix &R, const vpMatrix &Cpred, const vpColVector &biasPred,
                                  double k)
{
  const vpMatrix Ct = R.t() * Cpred * R;
  const vpColVector bt = R.t() * biasPred;
  for (unsigned int i = 0; i < 2; ++i)
    for (unsigned int j = 0; j < 2; ++j)
      if (!(std::fabs(s.cov[i][j] - Ct[i][j]) <= k * s.covSE[i][j]))
        return ::testing::AssertionFailure() << "tangent cov(" << i << "," << j << ") = " << s.cov[i][j] << ", predicted "
                                             << Ct[i][j] << ", |diff| = " << std::fabs(s.cov[i][j] - Ct[i][j]) << " > " << k
                                             << " SE = " << k * s.covSE[i][j];
  const double tr = Cpred[0][0] + Cpred[1][1] + Cpred[2][2];
  if (!(std::fabs(s.msAngle - tr) <= k * s.msAngleSE))
    return ::testing::AssertionFailure() << "E[theta^2] = " << s.msAngle << ", predicted tr(C) = " << tr << ", |diff| > "
                                         << k << " SE = " << k * s.msAngleSE;
  for (unsigned int i = 0; i < 3; ++i)
    if (!(std::fabs(s.mean[i] - bt[i]) <= k * s.meanSE[i]))
      return ::testing::AssertionFailure() << "bias[" << (i < 2 ? "t" : "n") << (i < 2 ? std::to_string(i + 1) : "")
                                           << "] = " << s.mean[i] << ", predicted " << bt[i] << ", |diff| = "
                                           << std::fabs(s.mean[i] - bt[i]) << " > " << k << " SE = " << k * s.meanSE[i];
  return ::testing::AssertionSuccess();
}

// Sensors whose hit points are collinear for every plane: the same alpha on three or more ring
// heights (parallel rays from origins on a line parallel to z_E). vpProximityArray rejects this
// layout (its L_e has rank 2 everywhere); the estimator takes any sensors.
std::vector<vpThinFieldSensor> sameAlphaSensors(unsigned int n)
{
  std::vector<vpThinFieldSensor> s;
  for (unsigned int i = 0; i < n; ++i)
    s.push_back(vpThinFieldSensor::fromRing(0.07, 0.055 - 0.11 * i / (n - 1), vpMath::rad(270.0)));
  return s;
}
vpColVector measureAll(const std::vector<vpThinFieldSensor> &s, const vpPlane &plane)
{
  vpColVector d(static_cast<unsigned int>(s.size()));
  for (unsigned int i = 0; i < d.size(); ++i)
    d[i] = *s[i].measure(plane);
  return d;
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// Exactness
// ---------------------------------------------------------------------------------------------

TEST(ProximityPlaneEstimator, ExactOnNoiseFreeReadingsOfThePaperArrays)
{
  std::mt19937 rng(11);
  checkExactOnArray(vpProximityArray::paperMinimal(), rng, 500);    // N = 3, exact plane
  checkExactOnArray(vpProximityArray::paperRedundant(), rng, 500);  // N = 4, total least squares
}

TEST(ProximityPlaneEstimator, ExactOnNoiseFreeReadingsOfOtherRingArrays)
{
  // N = 3 .. kMaxSensors, random alphas and radii, two rings.
  std::mt19937 rng(12);
  std::uniform_real_distribution<double> Ur(0.03, 0.12);
  for (unsigned int n = 3; n <= vpProximityArray::kMaxSensors; ++n) {
    std::vector<vpRingExtrinsics> x = randomExtrinsics(n, rng);
    for (auto &e : x)
      e.r = Ur(rng);
    const vpProximityArray a = n == 3 ? vpProximityArray(x) : vpProximityArray(x, randomC(n, rng));
    checkExactOnArray(a, rng, 50);
  }
}

TEST(ProximityPlaneEstimator, ExactOnNoiseFreeReadingsOfSensorsOffTheRings)
{
  std::mt19937 rng(13);
  for (unsigned int n = 3; n <= 8; ++n)
    for (int t = 0; t < 50; ++t) {
      const std::vector<vpThinFieldSensor> s = randomSensors(n, rng);
      const Est est(s);
      vpColVector delta;
      const vpPlane p = planeFacing(s, rng, delta);
      vpProximityPlaneFit fit;
      ASSERT_EQ(est.estimate(delta, fit), Est::OK);
      ASSERT_TRUE(fitsPlane(fit, p, n, 1e-12)) << "N = " << n << ", trial " << t;
    }
}

TEST(ProximityPlaneEstimator, NearlyCollinearHitsStayAccurate)
{
  // Three / four sensors whose alphas differ by 1e-6 rad: the hit points are within ~1e-7 m of a
  // line over 0.1 m (kappa ~ 1e-6, well above the threshold). The plane is still determined
  // exactly by noise-free readings; the rounding error of the fit grows like 1e-16 / kappa
  // (a plain 3x3 eigen-decomposition of the scatter gives ~1e-16 / kappa^2: 4e-5 here for N = 4).
  const double da = 1e-6;
  const double a0 = vpMath::rad(270.0);
  const vpProximityArray a3({{0.07, 0.055, a0}, {0.07, 0.0, a0 + da}, {0.07, -0.055, a0}});
  const vpProximityArray a4({{0.07, 0.055, a0}, {0.07, 0.02, a0 + da}, {0.07, -0.02, a0}, {0.07, -0.055, a0 + da}},
                            vpProximityArray::redundantC());
  std::mt19937 rng(14);
  for (const vpProximityArray *a : {&a3, &a4}) {
    const Est est(*a);
    double worst = 0.0;
    for (int t = 0; t < 200; ++t) {
      const Config c = randomConfig(*a, rng);
      vpProximityPlaneFit fit;
      ASSERT_EQ(est.estimate(c.delta, fit), Est::OK);
      worst = std::max(worst, (fit.normal - c.n).frobeniusNorm());
    }
    std::cout << "[ info ] nearly collinear hits, N = " << a->size() << ": worst |nhat - n| = " << worst << std::endl;
    EXPECT_LT(worst, 1e-8) << "N = " << a->size();
  }
}

// The redundant fit (N >= 4) on noisy readings: the total-least-squares plane of all N hits,
// computed here independently (the hit points m_i = S_i + delta_i n_Si, their centroid c, and the
// left singular vector of the smallest singular value of the centred 3xN matrix, Eigen's
// JacobiSVD), with D = -n . c and the residual of the header, the RMS distance of the N hits to
// that plane (= sigma_min / sqrt(N)). With 5 mm of noise the hits are not coplanar, so the TLS
// plane differs from the plane through any three of them (checked for every triple: its normal is
// off by more than 1e-5 rad and its sum of squared distances is larger). The paper's redundant
// array (tilted planes) and sensors off the rings, N = 4 to 8.
TEST(ProximityPlaneEstimator, RedundantFitIsTheTotalLeastSquaresPlaneOfAllHits)
{
  std::mt19937 rng(57);
  std::uniform_real_distribution<double> noise(-0.005, 0.005);
  int trials = 0;
  auto check = [&](const std::vector<vpThinFieldSensor> &s, const vpColVector &delta0, const std::string &what) {
    const unsigned int n = static_cast<unsigned int>(s.size());
    vpColVector delta = delta0;
    for (unsigned int i = 0; i < n; ++i)
      delta[i] += noise(rng);
    Eigen::Matrix3Xd m(3, n);
    Eigen::Vector3d axisSum = Eigen::Vector3d::Zero();
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int r = 0; r < 3; ++r) {
        m(r, i) = s[i].getOrigin()[r] + delta[i] * s[i].getAxis()[r];
        axisSum(r) += s[i].getAxis()[r];
      }
    const Eigen::Vector3d c = m.rowwise().mean();
    const Eigen::Matrix3Xd q = m.colwise() - c;
    const Eigen::JacobiSVD<Eigen::Matrix3Xd> svd(q, Eigen::ComputeFullU);
    Eigen::Vector3d nTls = svd.matrixU().col(2);
    if (nTls.dot(axisSum) > 0.0)
      nTls = -nTls;  // toward the sensors
    const double dTls = -nTls.dot(c);
    double ssTls = 0.0;
    for (unsigned int i = 0; i < n; ++i)
      ssTls += std::pow(nTls.dot(m.col(i)) + dTls, 2);
    const double rmsTls = std::sqrt(ssTls / n);
    ASSERT_NEAR(rmsTls, svd.singularValues()(2) / std::sqrt(static_cast<double>(n)), 1e-15) << what;

    vpProximityPlaneFit fit;
    ASSERT_EQ(Est(s).estimate(delta, fit), Est::OK) << what;
    const Eigen::Vector3d nFit(fit.normal[0], fit.normal[1], fit.normal[2]);
    EXPECT_LT((nFit - nTls).norm(), 1e-12) << what;
    EXPECT_NEAR(fit.distance, dTls, 1e-12) << what;
    EXPECT_NEAR(fit.residual, rmsTls, 1e-12 * rmsTls + 1e-17) << what;
    EXPECT_GT(fit.residual, 1e-5) << what << ": noisy hits are not coplanar";
    EXPECT_EQ(fit.nPoints, n) << what;

    // Not the plane through any three of the hits.
    for (unsigned int i = 0; i < n; ++i)
      for (unsigned int j = i + 1; j < n; ++j)
        for (unsigned int k = j + 1; k < n; ++k) {
          Eigen::Vector3d n3 = (m.col(j) - m.col(i)).cross(m.col(k) - m.col(i)).normalized();
          if (n3.dot(nTls) < 0.0)
            n3 = -n3;
          const double d3 = -n3.dot(m.col(i));
          double ss3 = 0.0;
          for (unsigned int h = 0; h < n; ++h)
            ss3 += std::pow(n3.dot(m.col(h)) + d3, 2);
          EXPECT_GT(std::atan2(n3.cross(nFit).norm(), n3.dot(nFit)), 1e-5)
              << what << ": the fit is the plane through hits " << i + 1 << ", " << j + 1 << ", " << k + 1;
          EXPECT_GT(ss3, ssTls * (1.0 + 1e-6)) << what << ", triple " << i + 1 << j + 1 << k + 1;
        }
    ++trials;
  };
  const vpProximityArray redundant = vpProximityArray::paperRedundant();
  std::vector<vpThinFieldSensor> paper;
  for (unsigned int i = 0; i < redundant.size(); ++i)
    paper.push_back(redundant.getSensor(i));
  for (int t = 0; t < 50; ++t) {
    const Config cfg = randomConfig(redundant, rng);
    check(paper, cfg.delta, "paper redundant array, trial " + std::to_string(t));
  }
  for (unsigned int n = 4; n <= 8; ++n)
    for (int t = 0; t < 20; ++t) {
      const std::vector<vpThinFieldSensor> s = randomSensors(n, rng);
      vpColVector delta;
      planeFacing(s, rng, delta);
      check(s, delta, "N = " + std::to_string(n) + " off the rings, trial " + std::to_string(t));
    }
  EXPECT_EQ(trials, 50 + 5 * 20);
}

// ---------------------------------------------------------------------------------------------
// Orientation and sign of D
// ---------------------------------------------------------------------------------------------

TEST(ProximityPlaneEstimator, NormalPointsTowardTheSensorsAndDFollowsVpPlane)
{
  std::mt19937 rng(21);
  for (const vpProximityArray &a : {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant()}) {
    const Est est(a);
    for (int t = 0; t < 200; ++t) {
      const Config c = randomConfig(a, rng);
      // The same plane with the opposite orientation gives the same readings (ray / plane
      // intersection), and the estimate is oriented toward the sensors whichever was used.
      const vpPlane flipped(-c.plane.getA(), -c.plane.getB(), -c.plane.getC(), -c.plane.getD());
      const vpColVector delta2 = a.measure(flipped);
      ASSERT_TRUE(nearVp(delta2, c.delta, a.size(), 1, 1e-15, 1e-15));
      const vpProximityPlaneFit fit = est.estimate(delta2);
      ASSERT_TRUE(fitsPlane(fit, c.plane, a.size(), 1e-12));
      for (unsigned int i = 0; i < a.size(); ++i) {
        const vpThinFieldSensor s = a.getSensor(i);
        EXPECT_LT(vpColVector::dotProd(fit.normal, s.getAxis()), 0.0) << "sensor " << i;
        // sensor origins on the positive side: n . S_i + D = delta_i (-n . n_Si) >= 0
        EXPECT_GT(vpColVector::dotProd(fit.normal, s.getOrigin()) + fit.distance, 0.0) << "sensor " << i;
      }
      EXPECT_GT(fit.distance, 0.0);  // these arrays sit around the origin of F_E, in front of the plane
      // Round trip: the estimated plane, as a vpPlane, gives back the readings.
      const vpPlane back(fit.normal[0], fit.normal[1], fit.normal[2], fit.distance);
      ASSERT_TRUE(nearVp(a.measure(back), c.delta, a.size(), 1, 0.0, 1e-12));
    }
  }
}

TEST(ProximityPlaneEstimator, DistanceIsNegativeWhenTheOriginIsBeyondThePlane)
{
  // Sensors 30 cm in front of F_E along y, looking along -y at the plane y = 0.1 (n = (0,1,0),
  // D = -0.1): the origin of F_E is on the side the normal does not point to.
  std::vector<vpThinFieldSensor> s;
  for (const auto &o : {vec3(0.05, 0.3, 0.05), vec3(-0.05, 0.3, 0.05), vec3(0.0, 0.3, -0.05), vec3(0.02, 0.3, -0.03)})
    s.emplace_back(o, vec3(0, -1, 0));
  for (unsigned int n : {3u, 4u}) {
    const std::vector<vpThinFieldSensor> sn(s.begin(), s.begin() + n);
    const Est est(sn);
    const vpPlane p(0, 1, 0, -0.1);
    vpColVector delta(n);
    for (unsigned int i = 0; i < n; ++i)
      delta[i] = *sn[i].measure(p);
    const vpProximityPlaneFit fit = est.estimate(delta);
    EXPECT_TRUE(fitsPlane(fit, p, n, 1e-14));
    EXPECT_LT(fit.distance, 0.0);
  }
}

// ---------------------------------------------------------------------------------------------
// Noise: bias and spread against error propagation
// ---------------------------------------------------------------------------------------------

// Readings with i.i.d. U[-a, a] noise, a = 5 mm (the paper, section IV): Sigma = a^2/3 I, at the
// paper's desired pose and at a tilted plane, for both arrays. Over M = 20000 seeded draws:
// - the covariance of nhat in the plane tangent to the unit sphere at n must match the first-order
//   propagation J Sigma J^T (J = d nhat / d delta by central differences, h = 1e-6 m), and
//   E[theta^2] must match tr(J Sigma J^T) (theta the angle between nhat and n);
// - the mean of nhat - n must match the second-order bias (a^2/6) sum_j d2 nhat / d delta_j^2
//   (second central differences, h = 1e-4 m). Its component along n, -E[theta^2]/2, is resolved
//   (~180 standard errors); the tangent components are below the standard error at this M.
// Tolerance: 4 Monte-Carlo standard errors computed from the same draws (sqrt(Var(y_i y_j) / M)
// for a covariance entry, sqrt(Var / M) for a mean), a chance failure probability ~1e-4 per entry
// for a correct prediction (61 other seeds pass). The neglected higher-order terms, measured with
// M = 1e6, are <= 0.4 % of the covariance and <= 0.3 % of the bias along n, i.e. <= 0.6 standard
// errors at M = 20000 (one SE is ~0.8 % of a covariance entry). The same tolerance rejects a noise
// variance 10 % off, the two classic mistakes (Sigma = a^2 I, Sigma = a^2/12 I) and a zero bias.
TEST(ProximityPlaneEstimator, NoiseBiasAndSpreadMatchErrorPropagation)
{
  const double a = 0.005;
  const double s2 = a * a / 3.0;
  const int M = 20000;
  struct Case {
    const char *name;
    vpProximityArray array;
    vpPlane plane;
  };
  const vpColVector nTilt = vec3(0.25, 0.93, -0.27).normalize();
  const std::vector<Case> cases = {
      {"minimal, desired pose (D = 0.2)", vpProximityArray::paperMinimal(), vpPlane(0, 1, 0, 0.2)},
      {"minimal, tilted (D = 0.4)", vpProximityArray::paperMinimal(), vpPlane(nTilt[0], nTilt[1], nTilt[2], 0.4)},
      {"redundant, desired pose (D = 0.2)", vpProximityArray::paperRedundant(), vpPlane(0, 1, 0, 0.2)},
      {"redundant, tilted (D = 0.4)", vpProximityArray::paperRedundant(), vpPlane(nTilt[0], nTilt[1], nTilt[2], 0.4)},
  };
  unsigned int seed = 31;
  for (const Case &c : cases) {
    const Est est(c.array);
    const vpColVector delta = c.array.measure(c.plane);
    const vpColVector n = normalOf(c.plane);
    const vpMatrix J = jacobian(est, delta, 1e-6);
    // J is orthogonal to n (the normal stays unit to first order).
    EXPECT_LT((n.t() * J).frobeniusNorm(), 1e-8 * J.frobeniusNorm()) << c.name;
    const vpMatrix C = J * J.t() * s2;
    const vpColVector bias2 = secondOrderBias(est, delta, s2, 1e-4);
    const NoiseStats s = monteCarlo(est, delta, n, J, a, M, seed++);

    const vpMatrix R = tangentFrame(n);
    const vpMatrix Ct = R.t() * C * R;
    const vpColVector bt = R.t() * bias2;
    const double tr = C[0][0] + C[1][1] + C[2][2];
    std::cout.precision(4);
    std::cout << "[ info ] " << c.name << ", M = " << M << ": E[theta] = " << vpMath::deg(s.meanAngle)
              << " deg (first order on the same draws " << vpMath::deg(s.meanAngleLin) << "), RMS theta = "
              << vpMath::deg(std::sqrt(s.msAngle)) << " deg +- " << vpMath::deg(0.5 * s.msAngleSE / std::sqrt(s.msAngle))
              << " (sqrt tr(J Sigma J^T) = " << vpMath::deg(std::sqrt(tr)) << ")" << std::endl;
    std::cout << "[ info ]   bias E[nhat - n] in (t1, t2, n): (" << s.mean[0] << ", " << s.mean[1] << ", " << s.mean[2]
              << ") +- (" << s.meanSE[0] << ", " << s.meanSE[1] << ", " << s.meanSE[2] << "), second order (" << bt[0]
              << ", " << bt[1] << ", " << bt[2] << "), -tr/2 = " << -0.5 * tr << std::endl;
    std::cout << "[ info ]   tangent cov (t1t1, t1t2, t2t2): (" << s.cov[0][0] << ", " << s.cov[0][1] << ", " << s.cov[1][1]
              << ") +- (" << s.covSE[0][0] << ", " << s.covSE[0][1] << ", " << s.covSE[1][1] << "), J Sigma J^T ("
              << Ct[0][0] << ", " << Ct[0][1] << ", " << Ct[1][1] << ")" << std::endl;

    EXPECT_TRUE(agrees(s, R, C, bias2, 4.0)) << c.name;
    // The first-order angle on the same draws: only the nonlinearity separates the two (~theta^2).
    EXPECT_NEAR(s.meanAngle, s.meanAngleLin, 0.02 * s.meanAngleLin) << c.name;
    // The check can fail: a wrong noise model is rejected.
    for (double f : {0.9, 1.1, 3.0, 0.25})
      EXPECT_FALSE(agrees(s, R, C * f, bias2 * f, 4.0)) << c.name << ", Sigma scaled by " << f;
    // ... and so is a zero bias: the second-order bias is resolved by the Monte-Carlo.
    EXPECT_FALSE(agrees(s, R, C, vpColVector(3, 0.0), 4.0)) << c.name << ", zero bias";
  }
}

// ---------------------------------------------------------------------------------------------
// Degenerate inputs
// ---------------------------------------------------------------------------------------------

TEST(ProximityPlaneEstimator, CollinearHitsAreReported)
{
  std::mt19937 rng(41);
  for (unsigned int n : {3u, 4u}) {
    const std::vector<vpThinFieldSensor> a = sameAlphaSensors(n);
    const Est est(a);
    std::uniform_real_distribution<double> Ud(0.1, 0.6);
    for (int t = 0; t < 50; ++t) {
      Config c;
      c.n = randomNormal(rng, 40.0);
      c.plane = vpPlane(c.n[0], c.n[1], c.n[2], Ud(rng));
      c.delta = measureAll(a, c.plane);
      vpProximityPlaneFit fit;
      fit.distance = 42.0;
      EXPECT_EQ(est.estimate(c.delta, fit), Est::COLLINEAR_HITS) << "N = " << n;
      EXPECT_EQ(fit.distance, 42.0) << "fit must be left unchanged";
      const Thrown e = thrown([&] { est.estimate(c.delta); });
      EXPECT_EQ(e.code, vpProximityException::degenerateGeometry);
      EXPECT_NE(e.message.find("collinear"), std::string::npos) << e.message;
    }
  }
  // Coincident hit points (the same sensor three times): kappa = 0.
  // (vpProximityArray rejects such a layout, see testProximityArray; the estimator takes any sensors.)
  const vpThinFieldSensor one = vpThinFieldSensor::fromRing(0.07, 0.0, vpMath::rad(270.0));
  const std::vector<vpThinFieldSensor> same{one, one, one};
  vpColVector dsame(3, *one.measure(vpPlane(0, 1, 0, 0.2)));
  vpProximityPlaneFit fit;
  EXPECT_EQ(Est(same).estimate(dsame, fit), Est::COLLINEAR_HITS);
  // Three sensors on a line, readings putting the hits on a line that is not the sensors' one.
  std::vector<vpThinFieldSensor> s;
  for (double x : {-0.05, 0.0, 0.05})
    s.emplace_back(vec3(x, 0.0, 0.0), vec3(0, -1, 0));
  const Est e3(s);
  vpColVector d(3);
  d[0] = 0.1;
  d[1] = 0.2;
  d[2] = 0.3;  // m_i = (x_i, -delta_i, 0) with delta_i = 0.2 + 2 x_i: a line in the x-y plane
  EXPECT_EQ(e3.estimate(d, fit), Est::COLLINEAR_HITS);
  d[1] = 0.2 + 1e-6;  // off the line by 1e-6 m over 0.2 m: a plane (through z_E-parallel lines)
  EXPECT_EQ(e3.estimate(d, fit), Est::OK);
  EXPECT_NEAR(std::fabs(fit.normal[2]), 1.0, 1e-9);
}

TEST(ProximityPlaneEstimator, NonFiniteReadingIsNotAHit)
{
  const vpProximityArray a = vpProximityArray::paperRedundant();
  const Est est(a);
  const vpColVector delta = a.desiredReadings(0.2);
  for (double bad : {std::nan(""), HUGE_VAL, -HUGE_VAL})
    for (unsigned int i = 0; i < a.size(); ++i) {
      vpColVector d = delta;
      d[i] = bad;
      vpProximityPlaneFit fit;
      fit.distance = 42.0;
      EXPECT_EQ(est.estimate(d, fit), Est::NOT_A_HIT) << "delta[" << i << "] = " << bad;
      EXPECT_EQ(fit.distance, 42.0);
      const Thrown e = thrown([&] { est.estimate(d); });
      EXPECT_EQ(e.code, vpProximityException::noIntersection);
      EXPECT_NE(e.message.find("sensor " + std::to_string(i + 1)), std::string::npos) << e.message;
    }
}

TEST(ProximityPlaneEstimator, NegativeReadingIsNotAHit)
{
  const vpProximityArray a = vpProximityArray::paperMinimal();
  const Est est(a);
  vpColVector d = a.desiredReadings(0.2);
  d[1] = -1e-3;
  vpProximityPlaneFit fit;
  EXPECT_EQ(est.estimate(d, fit), Est::NOT_A_HIT);
  EXPECT_EQ(thrown([&] { est.estimate(d); }).code, vpProximityException::noIntersection);
  d[1] = 0.0;  // a hit at the sensor's origin is a hit
  EXPECT_EQ(est.estimate(d, fit), Est::OK);
}

TEST(ProximityPlaneEstimator, WrongDimension)
{
  const vpProximityArray a = vpProximityArray::paperRedundant();
  const Est est(a);
  for (unsigned int n : {0u, 3u, 5u}) {
    vpProximityPlaneFit fit;
    fit.distance = 42.0;
    EXPECT_EQ(est.estimate(vpColVector(n, 0.2), fit), Est::BAD_DIMENSION) << n;
    EXPECT_EQ(fit.distance, 42.0);
    const Thrown e = thrown([&] { est.estimate(vpColVector(n, 0.2)); });
    EXPECT_EQ(e.code, vpProximityException::badDimension);
    EXPECT_NE(e.message.find("N = 4"), std::string::npos) << e.message;
  }
  // Sensor sets out of [3, kMaxSensors].
  const vpThinFieldSensor s(vec3(0, 0, 0), vec3(0, -1, 0));
  EXPECT_EQ(thrown([&] { Est e(std::vector<vpThinFieldSensor>(2, s)); }).code, vpProximityException::badDimension);
  EXPECT_EQ(thrown([&] { Est e(std::vector<vpThinFieldSensor>(vpProximityArray::kMaxSensors + 1, s)); }).code,
            vpProximityException::badDimension);
}

TEST(ProximityPlaneEstimator, StatusNamesAndFitResize)
{
  const std::vector<Est::Status> all = {Est::OK, Est::NOT_A_HIT, Est::COLLINEAR_HITS, Est::BAD_DIMENSION};
  for (std::size_t i = 0; i < all.size(); ++i)
    for (std::size_t j = 0; j < all.size(); ++j)
      EXPECT_EQ(std::string(Est::toString(all[i])) == Est::toString(all[j]), i == j);
  // A default fit has a 3-vector normal; an empty one is resized.
  EXPECT_EQ(vpProximityPlaneFit().normal.size(), 3u);
  const vpProximityArray a = vpProximityArray::paperMinimal();
  vpProximityPlaneFit fit;
  fit.normal = vpColVector();
  ASSERT_EQ(Est(a).estimate(a.desiredReadings(0.2), fit), Est::OK);
  EXPECT_TRUE(fitsPlane(fit, vpPlane(0, 1, 0, 0.2), 3, 1e-14));
}

// ---------------------------------------------------------------------------------------------
// Real-time use
// ---------------------------------------------------------------------------------------------

TEST(ProximityPlaneEstimator, EstimateDoesNotAllocate)
{
  VPPROX_REQUIRE_MALLOC_HOOK();
  {
    const long before = g_allocs;
    vpColVector v(6);
    ASSERT_GT(g_allocs - before, 0) << "the counting hook does not see allocations";
  }
  std::mt19937 rng(51);
  const unsigned int nMax = vpProximityArray::kMaxSensors;
  const vpProximityArray aMax(randomExtrinsics(nMax, rng), randomC(nMax, rng));
  for (const vpProximityArray &a :
       {vpProximityArray::paperMinimal(), vpProximityArray::paperRedundant(), convergingArray(), aMax}) {
    const Est est(a);
    const vpColVector delta = a.desiredReadings(0.3);
    vpColVector bad = delta;
    bad[0] = std::nan("");
    const vpColVector shortDelta(2, 0.1);
    vpProximityPlaneFit fit;
    const long before = g_allocs;
    for (int k = 0; k < 100; ++k) {
      (void)est.estimate(delta, fit);
      (void)est.estimate(bad, fit);
      (void)est.estimate(shortDelta, fit);
    }
    EXPECT_EQ(g_allocs - before, 0) << "allocations in estimate(), N = " << a.size();
  }
  // The collinear path (COLLINEAR_HITS) does not allocate either.
  const std::vector<vpThinFieldSensor> line = sameAlphaSensors(3);
  const Est est(line);
  const vpColVector delta = measureAll(line, vpPlane(0, 1, 0, 0.3));
  vpProximityPlaneFit fit;
  const long before = g_allocs;
  for (int k = 0; k < 100; ++k)
    EXPECT_EQ(est.estimate(delta, fit), Est::COLLINEAR_HITS);
  EXPECT_EQ(g_allocs - before, 0) << "allocations in estimate() on collinear hits";
}
