// SPDX-License-Identifier: GPL-2.0-or-later
// Small helpers shared by the simulator tests.
#pragma once

#include <visp3/core/vpArray2D.h>

#include "vpTestCompare.h"

namespace vpsim_test
{
/*! Adapts a ViSP 2-D array (operator[]) to vpprox_test::nearMatrix (operator()). */
template <typename T> struct View {
  const vpArray2D<T> &a;
  T operator()(unsigned i, unsigned j) const { return a[i][j]; }
};

inline ::testing::AssertionResult near(const vpArray2D<double> &a, const vpArray2D<double> &b, double abs_tol)
{
  if (a.getRows() != b.getRows() || a.getCols() != b.getCols())
    return ::testing::AssertionFailure() << "size " << a.getRows() << "x" << a.getCols() << " vs " << b.getRows() << "x"
                                         << b.getCols();
  return vpprox_test::nearMatrix(View<double>{a}, View<double>{b}, a.getRows(), a.getCols(), 0.0, abs_tol);
}
}  // namespace vpsim_test
