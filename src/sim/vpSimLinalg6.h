/*!
  \file vpSimLinalg6.h
  \brief Fixed-size 6x6 Cholesky factorization and solve for the simulator's Cartesian-to-joint
  conversion (internal to the sim library).

  They replace `Eigen::LLT<Matrix6d>` and `Matrix6d::ldlt().solve()`, whose generic small-size code
  cost about 250 ns per physics step (issue 7); these loops have fixed bounds and compile to
  straight-line code. test_sim_linalg checks them against Eigen: same factor and solution to
  round-off, and the same positive-definiteness decision.
*/
#pragma once

#include <cmath>

#include <Eigen/Core>

namespace vpSimLinalg
{
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/*! Cholesky factor of A - shift I: L L^T with L lower triangular (its strict upper part is left
    as is), and invDiag = 1 / diag(L). Reads the lower triangle of A only. Returns false when a
    pivot is not > 0, the test of Eigen::LLT: A - shift I is not positive definite to working
    precision. */
inline bool cholesky(const Mat6 &A, double shift, Mat6 &L, Vec6 &invDiag)
{
  for (int j = 0; j < 6; ++j) {
    double d = A(j, j) - shift;
    for (int k = 0; k < j; ++k) d -= L(j, k) * L(j, k);
    if (!(d > 0.0)) return false;  // also false for NaN
    d = std::sqrt(d);
    L(j, j) = d;
    const double inv = 1.0 / d;
    invDiag(j) = inv;
    for (int i = j + 1; i < 6; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= L(i, k) * L(j, k);
      L(i, j) = s * inv;
    }
  }
  return true;
}

/*! b <- (L L^T)^-1 b, L and invDiag from cholesky(). */
inline void choleskySolve(const Mat6 &L, const Vec6 &invDiag, Vec6 &b)
{
  for (int i = 0; i < 6; ++i) {  // L y = b
    double s = b(i);
    for (int k = 0; k < i; ++k) s -= L(i, k) * b(k);
    b(i) = s * invDiag(i);
  }
  for (int i = 5; i >= 0; --i) {  // L^T x = y
    double s = b(i);
    for (int k = i + 1; k < 6; ++k) s -= L(k, i) * b(k);
    b(i) = s * invDiag(i);
  }
}
}  // namespace vpSimLinalg
