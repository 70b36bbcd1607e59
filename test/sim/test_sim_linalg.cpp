// SPDX-License-Identifier: GPL-2.0-or-later
// The simulator's fixed-size 6x6 root-free Cholesky (src/sim/vpSimLinalg6.h) against Eigen's LLT
// and LDLT, which it replaces in the Cartesian-to-joint conversion: the factors reproduce A, the
// solution is Eigen's, and the positive-definiteness decision is Eigen::LLT's, on matrices whose
// eigenvalues are known by construction.
#include <cmath>
#include <limits>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/QR>

#include "vpSimLinalg6.h"

namespace
{
using vpSimLinalg::Mat6;
using vpSimLinalg::Vec6;

Mat6 randomOrthogonal(std::mt19937 &rng)
{
  std::normal_distribution<double> g;
  Mat6 X;
  for (int i = 0; i < 36; ++i) X(i) = g(rng);
  return Eigen::HouseholderQR<Mat6>(X).householderQ();
}

// Q diag(lambda) Q^T, symmetrised exactly.
Mat6 withEigenvalues(std::mt19937 &rng, const Vec6 &lambda)
{
  const Mat6 Q = randomOrthogonal(rng);
  Mat6 A = Q * lambda.asDiagonal() * Q.transpose();
  return 0.5 * (A + A.transpose());
}

// The conversion's matrices: J J^T of a random full-rank 6x7 Jacobian-like matrix.
Mat6 randomGram(std::mt19937 &rng)
{
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix<double, 6, 7> J;
  for (int i = 0; i < 42; ++i) J(i) = u(rng);
  return J * J.transpose();
}
}  // namespace

TEST(SimLinalg, FactorAndSolveMatchEigen)
{
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worstA = 0.0, worstX = 0.0;
  for (int trial = 0; trial < 500; ++trial) {
    const Mat6 A = randomGram(rng);
    Mat6 L = Mat6::Constant(std::numeric_limits<double>::quiet_NaN());  // only the strict lower part may be read
    Vec6 invD;
    ASSERT_TRUE(vpSimLinalg::ldlt(A, 0.0, L, invD)) << "trial " << trial;
    const Eigen::LLT<Mat6> llt(A);
    ASSERT_EQ(llt.info(), Eigen::Success);
    // L D L^T = A, and D = diag(L_llt)^2 (the two factorizations are the same one)
    Mat6 Lu = Mat6::Identity();
    Lu.triangularView<Eigen::StrictlyLower>() = L.triangularView<Eigen::StrictlyLower>();
    const Vec6 D = invD.cwiseInverse();
    worstA = std::max(worstA, (Lu * D.asDiagonal() * Lu.transpose() - A).norm() / A.norm());
    const Vec6 dLlt = Mat6(llt.matrixL()).diagonal().cwiseAbs2();
    EXPECT_LE((D - dLlt).norm(), 1e-12 * dLlt.norm()) << "trial " << trial;

    Vec6 b;
    for (int i = 0; i < 6; ++i) b(i) = u(rng);
    Vec6 x = b;
    vpSimLinalg::ldltSolve(L, invD, x);
    const Vec6 xe = A.ldlt().solve(b);
    const double cond = llt.rcond() > 0.0 ? 1.0 / llt.rcond() : std::numeric_limits<double>::infinity();
    const double relX = (x - xe).norm() / xe.norm();
    EXPECT_LE(relX, 1e-14 * cond) << "trial " << trial;
    worstX = std::max(worstX, relX / cond);
    EXPECT_LE((A * x - b).norm(), 1e-12 * (A.norm() * x.norm() + b.norm())) << "trial " << trial;
  }
  EXPECT_LE(worstA, 1e-14);
  std::printf("largest relative error: |L D L^T - A| / |A| %.2g, solution vs Eigen %.2g x cond(A)\n", worstA, worstX);
}

TEST(SimLinalg, ShiftedDecisionIsEigenLltsAndTheEigenvalues)
{
  // lambda_min(A) - shift > 0 <=> A - shift I positive definite; away from the boundary by 1e-6
  // relative, round-off cannot change the answer, and both factorizations must give it.
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> big(0.5, 3.0), rel(1e-6, 0.5);
  int positive = 0, negative = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    Vec6 lambda;
    for (int i = 0; i < 6; ++i) lambda(i) = big(rng);
    const double lmin = 1e-3 * big(rng);  // sigma_min ~ 0.03-0.05: the damping threshold's region
    lambda(trial % 6) = lmin;
    const Mat6 A = withEigenvalues(rng, lambda);
    const bool above = trial % 2 == 0;
    const double shift = above ? lmin * (1.0 - rel(rng)) : lmin * (1.0 + rel(rng));
    Mat6 L;
    Vec6 invD;
    const bool ours = vpSimLinalg::ldlt(A, shift, L, invD);
    Mat6 B = A;
    B.diagonal().array() -= shift;
    const bool eigen = Eigen::LLT<Mat6>(B).info() == Eigen::Success;
    EXPECT_EQ(ours, above) << "trial " << trial << ": lambda_min " << lmin << ", shift " << shift;
    EXPECT_EQ(ours, eigen) << "trial " << trial;
    (ours ? positive : negative)++;
  }
  EXPECT_EQ(positive, 1000);
  EXPECT_EQ(negative, 1000);
}

TEST(SimLinalg, RefusesSingularIndefiniteAndNonFinite)
{
  Mat6 L;
  Vec6 invD;
  Mat6 A = Mat6::Identity();
  A(3, 3) = 0.0;  // singular
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 0.0, L, invD));
  A(3, 3) = -1.0;  // indefinite
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 0.0, L, invD));
  A = Mat6::Identity();
  EXPECT_TRUE(vpSimLinalg::ldlt(A, 0.5, L, invD));
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 1.0, L, invD));  // I - I = 0
  A(2, 2) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 0.0, L, invD));
  A = Mat6::Identity();
  A(4, 1) = A(1, 4) = std::numeric_limits<double>::quiet_NaN();  // NaN off the diagonal reaches a pivot
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 0.0, L, invD));
  // indefinite with positive diagonal: [[1, 2], [2, 1]] in the last block
  A = Mat6::Identity();
  A(5, 4) = A(4, 5) = 2.0;
  EXPECT_FALSE(vpSimLinalg::ldlt(A, 0.0, L, invD));
}
