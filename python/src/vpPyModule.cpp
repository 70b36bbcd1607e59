// SPDX-License-Identifier: GPL-2.0-or-later
// visp_proximity._core: the Python module of the servo library, the simulator and the case-study
// runner (see docs/python.md). The package visp_proximity (__init__.py) re-exports it.
#include <pybind11/pybind11.h>

#include <visp_proximity/version.h>

#include "vpPyConvert.h"

namespace vpPy
{
void bindServo(py::module_ &m);
void bindSim(py::module_ &m);
void bindCase(py::module_ &m);
}  // namespace vpPy

PYBIND11_MODULE(_core, m)
{
  m.doc() = "Proximity-based control (Thomas & Chaumette, RA-L 2023) as a ViSP extension, a simulated Franka "
            "Panda and the paper's case study, with NumPy arrays in and out.";
  m.attr("__version__") = VPPROX_VERSION_STRING;
  vpPy::registerExceptions(m);
  vpPy::bindServo(m);
  vpPy::bindSim(m);
  vpPy::bindCase(m);
}
