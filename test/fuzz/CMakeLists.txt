# SPDX-License-Identifier: GPL-2.0-or-later
# libFuzzer target for the loaders of the input files (configuration, --set, data/panda.yaml, sweep files, the
# sweep's journal and shard files) (VPPROX_BUILD_FUZZ=ON, clang only; see
# scripts/fuzz.sh). The loader's sources are compiled straight into the fuzz binary, with
# yaml-cpp and Eigen only, so that the clang build stays small (no ViSP, no Bullet).
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "VPPROX_BUILD_FUZZ needs clang++ (libFuzzer); configure with CXX=clang++")
endif()
add_executable(fuzz_config
  fuzz_config.cpp
  ${PROJECT_SOURCE_DIR}/src/casestudy/vpCaseConfig.cpp
  ${PROJECT_SOURCE_DIR}/src/casestudy/vpSweepFile.cpp
  ${PROJECT_SOURCE_DIR}/src/casestudy/vpSweepRows.cpp
)
find_package(OpenSSL REQUIRED COMPONENTS Crypto)
# include/: vpPandaModel.h's plain data (vpPandaModelData) for the data file's mode and the sweep
# file's types (vpSweep.h): their ViSP headers only, nothing of ViSP or Bullet is linked.
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR}/src/casestudy/include ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(fuzz_config PRIVATE yaml-cpp Eigen3::Eigen OpenSSL::Crypto)
target_compile_definitions(fuzz_config PRIVATE VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}")
target_compile_options(fuzz_config PRIVATE -g -O1 -fno-omit-frame-pointer
                       -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
vpprox_set_warnings(fuzz_config)
