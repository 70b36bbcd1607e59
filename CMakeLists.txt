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
find_package(CLI11 CONFIG REQUIRED)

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
set(VPPROX_SANITIZE "" CACHE STRING "Sanitizers, e.g. address,undefined")

if(VPPROX_SANITIZE)
  add_compile_options(-fsanitize=${VPPROX_SANITIZE} -fno-omit-frame-pointer -fno-sanitize-recover=all)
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

add_subdirectory(src/proximity)   # visp_proximity::proximity  (ViSP only, no Bullet)
add_subdirectory(src/sim)         # visp_proximity::sim        (Bullet inside)
add_subdirectory(src/casestudy)   # internal: YAML configuration, runner, CSV (used by apps)
add_subdirectory(apps)

if(VPPROX_BUILD_TESTS)
  enable_testing()
  add_subdirectory(test)
endif()
if(VPPROX_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# ---------------------------------------------------------------------------
# Installation: a CMake package usable with find_package(visp_proximity)
# ---------------------------------------------------------------------------
include(CMakePackageConfigHelpers)
set(VPPROX_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/visp_proximity")
install(DIRECTORY include/visp_proximity DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(DIRECTORY data/ DESTINATION ${CMAKE_INSTALL_DATADIR}/visp_proximity/data)
install(EXPORT visp_proximityTargets NAMESPACE visp_proximity:: DESTINATION ${VPPROX_CMAKE_DIR})
configure_package_config_file(cmake/visp_proximityConfig.cmake.in
  "${PROJECT_BINARY_DIR}/visp_proximityConfig.cmake" INSTALL_DESTINATION ${VPPROX_CMAKE_DIR}
  PATH_VARS CMAKE_INSTALL_DATADIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/visp_proximityConfigVersion.cmake"
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES "${PROJECT_BINARY_DIR}/visp_proximityConfig.cmake"
              "${PROJECT_BINARY_DIR}/visp_proximityConfigVersion.cmake"
        DESTINATION ${VPPROX_CMAKE_DIR})
