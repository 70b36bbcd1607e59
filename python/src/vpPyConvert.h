// SPDX-License-Identifier: GPL-2.0-or-later
/*!
  \file vpPyConvert.h
  \brief NumPy <-> ViSP conversions of the Python module, and its exceptions.

  Inputs: any object NumPy turns into an array of a real number type (float64, float32, signed or
  unsigned integers; a list of numbers too) of the exact shape asked for, every entry finite.
  Anything else raises ValueError naming the argument, the shape or dtype received and what is
  allowed. Outputs are new float64 NumPy arrays (a copy of the small ViSP value).
*/
#pragma once

#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <visp3/core/vpColVector.h>
#include <visp3/core/vpHomogeneousMatrix.h>
#include <visp3/core/vpMatrix.h>
#include <visp3/core/vpPlane.h>
#include <visp3/core/vpRowVector.h>

#include <Eigen/Core>

namespace vpPy
{
namespace py = pybind11;

/*! A 1-D array of \p n entries (any n when \p n < 0) as a vpColVector. \throw py::value_error. */
vpColVector toColVector(const py::handle &obj, const char *name, long n = -1);
/*! A 2-D array \p rows x \p cols (any when negative) as a vpMatrix. \throw py::value_error. */
vpMatrix toMatrix(const py::handle &obj, const char *name, long rows = -1, long cols = -1);
/*! A 4x4 rigid transform (last row 0 0 0 1, rotation orthonormal to 1e-6). \throw py::value_error. */
vpHomogeneousMatrix toHomogeneous(const py::handle &obj, const char *name);
/*! A plane as 4 numbers (A, B, C, D): {x : (A, B, C) . x + D = 0}. \throw py::value_error. */
vpPlane toPlane(const py::handle &obj, const char *name);
/*! A finite number. \throw py::value_error. */
double toFinite(double x, const char *name);

py::array_t<double> toNumpy(const vpColVector &v);
py::array_t<double> toNumpy(const vpRowVector &v);
py::array_t<double> toNumpy(const vpMatrix &m);
py::array_t<double> toNumpy(const vpHomogeneousMatrix &m);
py::array_t<double> toNumpy(const vpPlane &p);  //!< (A, B, C, D)
/*! Any Eigen dense matrix as a float64 array (1-D for a column vector, 2-D otherwise). */
template <typename Derived>
py::array_t<double> eigenToNumpy(const Eigen::MatrixBase<Derived> &m, bool vector = Derived::ColsAtCompileTime == 1)
{
  if (vector) {
    py::array_t<double> a(static_cast<py::ssize_t>(m.size()));
    auto r = a.mutable_unchecked<1>();
    for (Eigen::Index i = 0; i < m.size(); ++i) r(i) = m(i);
    return a;
  }
  py::array_t<double> a({static_cast<py::ssize_t>(m.rows()), static_cast<py::ssize_t>(m.cols())});
  auto r = a.mutable_unchecked<2>();
  for (Eigen::Index i = 0; i < m.rows(); ++i)
    for (Eigen::Index j = 0; j < m.cols(); ++j) r(i, j) = m(i, j);
  return a;
}
/*! A 2-D array rows x cols (exact) as an Eigen fixed-size matrix. \throw py::value_error. */
template <typename Mat>
Mat toEigen(const py::handle &obj, const char *name)
{
  const vpMatrix m = toMatrix(obj, name, Mat::RowsAtCompileTime, Mat::ColsAtCompileTime);
  Mat out;
  for (int i = 0; i < Mat::RowsAtCompileTime; ++i)
    for (int j = 0; j < Mat::ColsAtCompileTime; ++j) out(i, j) = m[i][j];
  return out;
}

/*! Registers the exception classes (VispError and its subclasses) in \p m and the translator of
    the library's C++ exceptions into them. */
void registerExceptions(py::module_ &m);
}  // namespace vpPy
