# SPDX-License-Identifier: GPL-2.0-or-later
cmake_minimum_required(VERSION 3.16)
project(visp_proximity VERSION 0.1.0 LANGUAGES CXX)

# ---------------------------------------------------------------------------
# Dependencies (all from Debian packages, see scripts/setup.sh)
# ---------------------------------------------------------------------------
find_package(VISP 3.5 REQUIRED COMPONENTS visp_core visp_visual_features visp_vs visp_robot)  # sets C++17 and -fopenmp
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)   # double-precision Bullet
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(VPPROX_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(VPPROX_TOP_LEVEL ON)
endif()
option(VPPROX_BUILD_TESTS "Build the test suite" ${VPPROX_TOP_LEVEL})
option(VPPROX_BUILD_BENCH "Build the benchmarks" ${VPPROX_TOP_LEVEL})
option(VPPROX_BUILD_FUZZ "Build the libFuzzer targets (needs clang)" OFF)
# The case-study library and the tools (vpprox_case, vpprox_sweep, vpprox_stability_map); OFF builds
# and installs the two libraries alone (the shared-build consumer test does that).
option(VPPROX_BUILD_TOOLS "Build and install the case-study tools" ON)
# Static by default; ON gives libvisp_proximity.so and libvisp_proximity_sim.so with a SOVERSION.
option(BUILD_SHARED_LIBS "Build shared libraries" OFF)
set(VPPROX_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

if(VPPROX_SANITIZE)
  # -g1 (line tables: a report still names file and line) after the build type's -g: full debug
  # info of the instrumented code is most of the sanitizer build's compile time.
  add_compile_options(-fsanitize=${VPPROX_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all -g1)
  add_link_options(-fsanitize=${VPPROX_SANITIZE})
endif()

# Warnings only for our own targets, only when top-level.
function(vpprox_set_warnings target)
  if(VPPROX_TOP_LEVEL)
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wshadow -Wno-unused-parameter)
  endif()
endfunction()

include(GNUInstallDirs)
set(VPPROX_DATA_DIR "${PROJECT_SOURCE_DIR}/data")
set(VPPROX_CONFIG_DIR "${PROJECT_SOURCE_DIR}/config")
# Installed layout: <prefix>/share/visp_proximity/{config,data,scripts,examples}, the same tree as the
# repository's, so that a path relative to the repository root (robot.model_file: data/panda.yaml)
# is also relative to the installed package root.
set(VPPROX_INSTALL_PKGDATADIR "${CMAKE_INSTALL_DATADIR}/visp_proximity")
# 0.x: every minor version may change the ABI, hence major.minor as the SOVERSION.
set(VPPROX_SOVERSION "${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}")
if(BUILD_SHARED_LIBS)
  # Installed executables find the installed shared libraries wherever the prefix is moved.
  file(RELATIVE_PATH _vpprox_bin_to_lib "/${CMAKE_INSTALL_BINDIR}" "/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_INSTALL_RPATH "$ORIGIN/${_vpprox_bin_to_lib}")
endif()

# visp_proximity/version.h, generated from the project's version.
configure_file(cmake/version.h.in "${PROJECT_BINARY_DIR}/include/visp_proximity/version.h" @ONLY)

add_subdirectory(src/proximity)   # visp_proximity::proximity  (ViSP only, no Bullet)
add_subdirectory(src/sim)         # visp_proximity::sim        (Bullet inside)
if(VPPROX_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
  add_subdirectory(src/casestudy) # internal: YAML configuration, runner, CSV (used by apps)
  add_subdirectory(apps)
endif()

if(VPPROX_BUILD_TESTS AND NOT VPPROX_BUILD_TOOLS)
  message(FATAL_ERROR "VPPROX_BUILD_TESTS needs VPPROX_BUILD_TOOLS (the tests use the case-study library)")
endif()
if(VPPROX_BUILD_BENCH AND NOT VPPROX_BUILD_TOOLS)
  message(FATAL_ERROR "VPPROX_BUILD_BENCH needs VPPROX_BUILD_TOOLS (the benchmarks use the case-study library)")
endif()
if(VPPROX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(VPPROX_BUILD_BENCH)
  add_subdirectory(bench)
endif()
# Python bindings (python/): the module visp_proximity, built when an interpreter with its headers
# and pybind11 are found. The interpreter is Debian's /usr/bin/python3 unless Python3_EXECUTABLE is
# given: the python3 first on PATH may be another one, without Debian's numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Interpreter the Python module is built for")
endif()
set(_vpprox_python_default OFF)
if(VPPROX_BUILD_TOOLS)
  find_package(Python3 COMPONENTS Interpreter Development.Module QUIET)
  if(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
    if(pybind11_FOUND)
      set(_vpprox_python_default ON)
    endif()
  endif()
endif()
option(VPPROX_BUILD_PYTHON "Build the Python module visp_proximity (needs Python3 and pybind11)" ${_vpprox_python_default})
if(VPPROX_BUILD_PYTHON)
  if(NOT VPPROX_BUILD_TOOLS)
    message(FATAL_ERROR "VPPROX_BUILD_PYTHON needs VPPROX_BUILD_TOOLS (the module binds the case-study runner)")
  endif()
  add_subdirectory(python)
endif()

add_subdirectory(docs)            # the `doc` target (Doxygen API documentation), when doxygen is found

# ---------------------------------------------------------------------------
# Installation: a CMake package with components, a pkg-config file, the tools, a Debian package
# ---------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
set(VPPROX_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/visp_proximity")
install(DIRECTORY include/visp_proximity DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES "${PROJECT_BINARY_DIR}/include/visp_proximity/version.h"
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/visp_proximity)
install(DIRECTORY data/ DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/data)
install(FILES apps/examples/servo_on_robot.cpp DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/examples)
if(VPPROX_BUILD_TOOLS)
  # The tools' configuration and the plotting / report scripts (the tools are installed by apps/).
  install(DIRECTORY config/ DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/config)
  install(PROGRAMS scripts/plot_results.py scripts/plot_sweep.py scripts/make_report.py
          DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/scripts)
endif()
install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity)
install(FILES cmake/copyright.in DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity RENAME copyright)
# One export set per component: the package's config includes only the requested ones, and finds
# only their dependencies.
install(EXPORT visp_proximity_proximityTargets NAMESPACE visp_proximity:: DESTINATION ${VPPROX_CMAKE_DIR})
install(EXPORT visp_proximity_simTargets NAMESPACE visp_proximity:: DESTINATION ${VPPROX_CMAKE_DIR})
configure_package_config_file(cmake/visp_proximityConfig.cmake.in
  "${PROJECT_BINARY_DIR}/visp_proximityConfig.cmake" INSTALL_DESTINATION ${VPPROX_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/visp_proximityConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/visp_proximityConfig.cmake"
              "${PROJECT_BINARY_DIR}/visp_proximityConfigVersion.cmake"
        DESTINATION ${VPPROX_CMAKE_DIR})

# pkg-config: visp_proximity (the servo library) and visp_proximity_sim (the simulator). The
# prefix is computed from the .pc file's own place, so a moved prefix keeps working.
file(RELATIVE_PATH VPPROX_PC_TO_PREFIX "/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/")
string(REGEX REPLACE "/$" "" VPPROX_PC_TO_PREFIX "${VPPROX_PC_TO_PREFIX}")
foreach(pc visp_proximity visp_proximity_sim)
  configure_file(cmake/${pc}.pc.in "${PROJECT_BINARY_DIR}/${pc}.pc" @ONLY)
  install(FILES "${PROJECT_BINARY_DIR}/${pc}.pc" DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endforeach()

include(cmake/vpproxCPack.cmake)
