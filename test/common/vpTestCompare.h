// SPDX-License-Identifier: GPL-2.0-or-later
// Matrix comparison helper for tests: reports the first differing entry.
#pragma once
#include <cmath>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

namespace vpprox_test
{
/*! Compares two matrix-like objects (rows(), cols() or getRows(), operator()(i,j)) entry by entry:
    |a - b| <= abs_tol + rel_tol * max(|a|,|b|). Names the first entry that differs. */
template <typename A, typename B>
::testing::AssertionResult nearMatrix(const A &a, const B &b, unsigned rows, unsigned cols, double rel_tol,
                                      double abs_tol = 0.0)
{
  for (unsigned i = 0; i < rows; ++i)
    for (unsigned j = 0; j < cols; ++j) {
      const double x = a(i, j), y = b(i, j);
      const double tol = abs_tol + rel_tol * std::max(std::fabs(x), std::fabs(y));
      if (!(std::fabs(x - y) <= tol)) {
        std::ostringstream os;
        os.precision(17);
        os << "entry (" << i << "," << j << "): " << x << " vs " << y << ", |diff| = " << std::fabs(x - y)
           << " > tol " << tol;
        return ::testing::AssertionFailure() << os.str();
      }
    }
  return ::testing::AssertionSuccess();
}
}  // namespace vpprox_test
