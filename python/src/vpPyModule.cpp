// SPDX-License-Identifier: GPL-2.0-or-later
// visp_proximity._core: the Python module of the servo library, the simulator and the case-study
// runner (see docs/python.md). The package visp_proximity (__init__.py) re-exports it.
#include <dlfcn.h>

#include <filesystem>

#include <pybind11/pybind11.h>

#include <casestudy/vpPackagePaths.h>

#include <visp_proximity/version.h>

#include "vpPyConvert.h"

namespace vpPy
{
void bindServo(py::module_ &m);
void bindSim(py::module_ &m);
void bindCase(py::module_ &m);
}  // namespace vpPy

namespace
{
// The installed package root, <prefix>/share/visp_proximity, from this module's own path
// (<prefix>/lib/python3/dist-packages/visp_proximity/_core....so): the interpreter is /usr/bin/python3
// whatever the prefix, so the tools' rule (the root next to the executable) does not apply. In the
// build tree the folder does not exist and the source tree is the root, as for the tools.
void setPackageRootFromModule()
{
  Dl_info info{};
  if (dladdr(reinterpret_cast<void *>(&setPackageRootFromModule), &info) == 0 || !info.dli_fname) return;
  const std::filesystem::path here = std::filesystem::path(info.dli_fname).parent_path();
  vpSetPackageRoot((here / VPPROX_PYMOD_TO_PKGDATA).lexically_normal().string());
}
}  // namespace

PYBIND11_MODULE(_core, m)
{
  setPackageRootFromModule();
  m.doc() = "Proximity-based control (Thomas & Chaumette, RA-L 2023) as a ViSP extension, a simulated Franka "
            "Panda and the paper's case study, with NumPy arrays in and out.";
  m.attr("__version__") = VPPROX_VERSION_STRING;
  vpPy::registerExceptions(m);
  vpPy::bindServo(m);
  vpPy::bindSim(m);
  vpPy::bindCase(m);
}
