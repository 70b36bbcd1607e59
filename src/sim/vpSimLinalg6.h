// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpSimLinalg6.h
  \brief Fixed-size 6x6 root-free Cholesky (L D L^T) factorization and solve for the simulator's
  Cartesian-to-joint conversion (internal to the sim library).

  They replace `Eigen::LLT<Matrix6d>` (the positive-definiteness test) and
  `Matrix6d::ldlt().solve()`, whose generic small-size code cost about 250 ns per physics step
  (issue 7). These loops have fixed bounds, no pivoting (the matrices are symmetric positive
  definite when they are used) and no square root: one division per column. test_sim_linalg checks
  them against Eigen: same solution to round-off, and the same positive-definiteness decision.
*/
#pragma once

#include <Eigen/Core>

namespace vpSimLinalg
{
using Mat6 = Eigen::Matrix<double, 6, 6>;
using Vec6 = Eigen::Matrix<double, 6, 1>;

/*! A - shift I = L D L^T with L unit lower triangular (its strict lower part is written; the
    diagonal and upper part are left as they are) and D diagonal, returned as invD = 1 / diag(D).
    Reads the lower triangle of A only. Returns false as soon as a pivot D_jj is not > 0 (also
    for NaN): A - shift I is not positive definite to working precision (D_jj = L_jj^2 of the
    Cholesky factor: the test of Eigen::LLT). */
inline bool ldlt(const Mat6 &A, double shift, Mat6 &L, Vec6 &invD)
{
  Mat6 W;  // W(i, k) = L(i, k) D_kk, k < i
  for (int j = 0; j < 6; ++j) {
    double d = A(j, j) - shift;
    for (int k = 0; k < j; ++k) d -= W(j, k) * L(j, k);
    if (!(d > 0.0)) return false;
    const double inv = 1.0 / d;
    invD(j) = inv;
    for (int i = j + 1; i < 6; ++i) {
      double s = A(i, j);
      for (int k = 0; k < j; ++k) s -= W(i, k) * L(j, k);
      W(i, j) = s;
      L(i, j) = s * inv;
    }
  }
  return true;
}

/*! b <- (L D L^T)^-1 b, L and invD from ldlt(). */
inline void ldltSolve(const Mat6 &L, const Vec6 &invD, Vec6 &b)
{
  for (int i = 1; i < 6; ++i)  // L y = b (unit diagonal)
    for (int k = 0; k < i; ++k) b(i) -= L(i, k) * b(k);
  for (int i = 0; i < 6; ++i) b(i) *= invD(i);  // D z = y
  for (int i = 4; i >= 0; --i)  // L^T x = z
    for (int k = i + 1; k < 6; ++k) b(i) -= L(k, i) * b(k);
}
}  // namespace vpSimLinalg
