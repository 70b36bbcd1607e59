# SPDX-License-Identifier: GPL-2.0-or-later
# casestudy - internal library of the case-study apps: YAML configuration and its validation,
# the scene built from it, the closed-loop runner, CSV output. Not installed.
add_library(casestudy STATIC
  vpCaseConfig.cpp
  vpCaseScene.cpp
  vpCaseSetup.cpp
  vpCaseRunner.cpp
  vpCasePlant.cpp
  vpClosedLoop.cpp
  vpCaseNormalEstimate.cpp
  vpCsvLog.cpp
  vpOutputFile.cpp
  vpCasePrediction.cpp
  vpCaseDynamics.cpp
  vpCaseDomain.cpp
  vpSweep.cpp
  vpPackagePaths.cpp
  vpSweepFile.cpp
  vpSweepRows.cpp
  vpSchemaDoc.cpp
  vpCaseCalibration.cpp
)
target_include_directories(casestudy PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
# OpenSSL's libcrypto: SHA-256 of the sweeps' inputs and rows (provenance, checksums).
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
target_link_libraries(casestudy PUBLIC proximity sim yaml-cpp PRIVATE Eigen3::Eigen OpenSSL::Crypto)
target_compile_definitions(casestudy PUBLIC VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}"
                                            VPPROX_SOURCE_ROOT="${PROJECT_SOURCE_DIR}")
# vpPackageRoot(): the installed <prefix>/share/visp_proximity is found from the executable in
# <prefix>/bin by this relative path (a moved prefix keeps working).
file(RELATIVE_PATH _vpprox_bin_to_pkgdata "/${CMAKE_INSTALL_BINDIR}" "/${VPPROX_INSTALL_PKGDATADIR}")
set_property(SOURCE vpPackagePaths.cpp APPEND PROPERTY COMPILE_DEFINITIONS VPPROX_BIN_TO_PKGDATA="${_vpprox_bin_to_pkgdata}")
vpprox_set_warnings(casestudy)
