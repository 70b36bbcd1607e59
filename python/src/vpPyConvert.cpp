// SPDX-License-Identifier: GPL-2.0-or-later
#include "vpPyConvert.h"

#include <cmath>
#include <sstream>

#include <visp3/core/vpException.h>
#include <visp3/robot/vpRobotException.h>

#include <visp_proximity/sim/vpSimException.h>
#include <visp_proximity/vpProximityException.h>

#include <casestudy/vpCaseConfig.h>
#include <casestudy/vpOutputFile.h>

namespace vpPy
{
namespace
{
std::string shapeText(const py::array &a)
{
  std::ostringstream os;
  os << "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) os << (i ? ", " : "") << a.shape(i);
  if (a.ndim() == 1) os << ",";
  os << ")";
  return os.str();
}

std::string wanted(long rows, long cols)
{
  auto one = [](long k) { return k < 0 ? std::string("any") : std::to_string(k); };
  return cols == -2 ? "(" + one(rows) + ",)" : "(" + one(rows) + ", " + one(cols) + ")";
}

// The object as a C-contiguous float64 array, after checking that NumPy sees it as real numbers.
py::array_t<double, py::array::c_style> asFloat64(const py::handle &obj, const char *name)
{
  if (obj.is_none()) throw py::value_error(std::string("argument '") + name + "': None given, expected a float64 array");
  py::array a;
  try {
    a = py::module_::import("numpy").attr("asarray")(obj);
  } catch (py::error_already_set &) {
    throw py::value_error(std::string("argument '") + name + "': not convertible to a NumPy array");
  }
  const char kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u') {
    const std::string dt = py::str(a.dtype());
    throw py::value_error(std::string("argument '") + name + "': dtype " + dt +
                          " refused; allowed: a real number type (float64, float32, integers)");
  }
  return py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(a);
}

void checkFinite(const double *p, py::ssize_t n, const char *name, long cols)
{
  for (py::ssize_t k = 0; k < n; ++k)
    if (!std::isfinite(p[k])) {
      std::ostringstream os;
      os << "argument '" << name << "': entry ";
      if (cols > 0)
        os << "[" << k / cols << ", " << k % cols << "]";
      else
        os << "[" << k << "]";
      os << " is " << p[k] << "; every entry must be finite";
      throw py::value_error(os.str());
    }
}
}  // namespace

vpColVector toColVector(const py::handle &obj, const char *name, long n)
{
  const auto a = asFloat64(obj, name);
  if (a.ndim() != 1 || (n >= 0 && a.shape(0) != n))
    throw py::value_error(std::string("argument '") + name + "': shape " + shapeText(a) + " refused; expected " +
                          wanted(n, -2));
  checkFinite(a.data(), a.size(), name, -1);
  vpColVector v(static_cast<unsigned int>(a.shape(0)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) v[static_cast<unsigned int>(i)] = a.data()[i];
  return v;
}

vpMatrix toMatrix(const py::handle &obj, const char *name, long rows, long cols)
{
  const auto a = asFloat64(obj, name);
  if (a.ndim() != 2 || (rows >= 0 && a.shape(0) != rows) || (cols >= 0 && a.shape(1) != cols))
    throw py::value_error(std::string("argument '") + name + "': shape " + shapeText(a) + " refused; expected " +
                          wanted(rows, cols));
  checkFinite(a.data(), a.size(), name, static_cast<long>(a.shape(1)));
  vpMatrix m(static_cast<unsigned int>(a.shape(0)), static_cast<unsigned int>(a.shape(1)));
  for (py::ssize_t i = 0; i < a.shape(0); ++i)
    for (py::ssize_t j = 0; j < a.shape(1); ++j)
      m[static_cast<unsigned int>(i)][static_cast<unsigned int>(j)] = a.data()[i * a.shape(1) + j];
  return m;
}

vpHomogeneousMatrix toHomogeneous(const py::handle &obj, const char *name)
{
  const vpMatrix m = toMatrix(obj, name, 4, 4);
  vpHomogeneousMatrix M;
  for (unsigned int i = 0; i < 4; ++i)
    for (unsigned int j = 0; j < 4; ++j) M[i][j] = m[i][j];
  if (!M.isAnHomogeneousMatrix(1e-6))
    throw py::value_error(std::string("argument '") + name +
                          "': not a rigid transform (allowed: a rotation orthonormal to 1e-6 and a last row 0 0 0 1)");
  return M;
}

vpPlane toPlane(const py::handle &obj, const char *name)
{
  const vpColVector p = toColVector(obj, name, 4);
  return vpPlane(p[0], p[1], p[2], p[3]);
}

double toFinite(double x, const char *name)
{
  if (!std::isfinite(x))
    throw py::value_error(std::string("argument '") + name + "' is " + std::to_string(x) + "; it must be finite");
  return x;
}

py::array_t<double> toNumpy(const vpColVector &v)
{
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data, v.data + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> toNumpy(const vpRowVector &v)
{
  py::array_t<double> a(static_cast<py::ssize_t>(v.size()));
  std::copy(v.data, v.data + v.size(), a.mutable_data());
  return a;
}

py::array_t<double> toNumpy(const vpMatrix &m)
{
  py::array_t<double> a({static_cast<py::ssize_t>(m.getRows()), static_cast<py::ssize_t>(m.getCols())});
  std::copy(m.data, m.data + m.size(), a.mutable_data());  // both row-major
  return a;
}

py::array_t<double> toNumpy(const vpHomogeneousMatrix &m)
{
  py::array_t<double> a({py::ssize_t(4), py::ssize_t(4)});
  std::copy(m.data, m.data + 16, a.mutable_data());
  return a;
}

py::array_t<double> toNumpy(const vpPlane &p)
{
  py::array_t<double> a(4);
  double *d = a.mutable_data();
  d[0] = p.getA();
  d[1] = p.getB();
  d[2] = p.getC();
  d[3] = p.getD();
  return a;
}

namespace
{
const char *proximityCodeName(int c)
{
  switch (c) {
  case vpProximityException::badDimension: return "badDimension";
  case vpProximityException::invalidNormal: return "invalidNormal";
  case vpProximityException::sensorNotFacing: return "sensorNotFacing";
  case vpProximityException::degenerateGeometry: return "degenerateGeometry";
  case vpProximityException::badCombination: return "badCombination";
  case vpProximityException::badParameter: return "badParameter";
  case vpProximityException::noIntersection: return "noIntersection";
  case vpProximityException::axisNotUnit: return "axisNotUnit";
  case vpProximityException::noFacingPlane: return "noFacingPlane";
  case vpProximityException::nonFinite: return "nonFinite";
  case vpProximityException::unidentifiable: return "unidentifiable";
  default: return "";
  }
}

const char *simCodeName(int c)
{
  switch (c) {
  case vpSimException::badModelFile: return "badModelFile";
  case vpSimException::badDimension: return "badDimension";
  case vpSimException::badParameter: return "badParameter";
  case vpSimException::badState: return "badState";
  default: return "";
  }
}

const char *robotCodeName(int c)
{
  switch (c) {
  case vpRobotException::wrongStateError: return "wrongStateError";
  case vpRobotException::constructionError: return "constructionError";
  case vpRobotException::communicationError: return "communicationError";
  case vpRobotException::lowLevelError: return "lowLevelError";
  case vpRobotException::positionOutOfRangeError: return "positionOutOfRangeError";
  default: return "";
  }
}

// Borrowed for the life of the process (never released: no destructor runs after the interpreter ends).
py::handle gVispError, gProximityError, gSimError, gRobotError, gConfigError, gWriteError;

void raise(py::handle type, int code, const char *codeName, const std::string &message)
{
  py::object e = py::reinterpret_borrow<py::object>(type)(message);
  e.attr("code") = code;
  e.attr("code_name") = codeName;
  e.attr("message") = message;
  PyErr_SetObject(type.ptr(), e.ptr());
}
}  // namespace

void registerExceptions(py::module_ &m)
{
  auto make = [&](const char *name, PyObject *base, const char *doc) {
    py::object t = py::reinterpret_steal<py::object>(
        PyErr_NewExceptionWithDoc((std::string("visp_proximity.") + name).c_str(), doc, base, nullptr));
    if (!t) throw py::error_already_set();
    m.attr(name) = t;
    return t.release();  // the module keeps one reference, this file the other
  };
  gVispError = make("VispError", PyExc_RuntimeError,
                    "An error of the C++ library. Attributes: code (the C++ vpException code, int), code_name (the "
                    "enumerator's name, e.g. 'sensorNotFacing'), message (the C++ message: it names the quantity, "
                    "its value and what is allowed).");
  gProximityError = make("ProximityError", gVispError.ptr(),
                         "vpProximityException: bad input or degenerate geometry in the servo library (codes 1000+).");
  gSimError = make("SimError", gVispError.ptr(), "vpSimException: an error of the simulator (codes 2000+).");
  gRobotError = make("RobotError", gVispError.ptr(),
                     "vpRobotException: a call the robot's state does not allow (e.g. wrongStateError).");
  gConfigError = make("ConfigError", gVispError.ptr(),
                      "vpConfigError: a configuration refused (the message names the file, the key and the allowed "
                      "range). code is 0.");
  gWriteError = make("WriteError", gVispError.ptr(),
                     "vpWriteError: a result file could not be written (code is the errno, 0 when no system call "
                     "failed).");

  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const vpProximityException &e) {
      raise(gProximityError, e.getCode(), proximityCodeName(e.getCode()), e.getStringMessage());
    } catch (const vpSimException &e) {
      raise(gSimError, e.getCode(), simCodeName(e.getCode()), e.getStringMessage());
    } catch (const vpRobotException &e) {
      raise(gRobotError, e.getCode(), robotCodeName(e.getCode()), e.getStringMessage());
    } catch (const vpException &e) {
      raise(gVispError, e.getCode(), "", e.getStringMessage());
    } catch (const vpConfigError &e) {
      raise(gConfigError, 0, "", e.what());
    } catch (const vpWriteError &e) {
      raise(gWriteError, e.osError(), "", e.what());
    }
  });
}
}  // namespace vpPy
