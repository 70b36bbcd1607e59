# SPDX-License-Identifier: GPL-2.0-or-later
# Benchmarks (issue 7): one Google Benchmark binary. Not a timed ctest; two checks so it can't rot:
# bench_smoke (every benchmark once, briefly: a crash or a benchmark's error fails it) and
# bench_check (the "both results equal" precondition, also as the gtest test_bench_equal).
find_package(benchmark REQUIRED)

add_library(vpprox_bench_common STATIC vpBenchControl.cpp)
target_link_libraries(vpprox_bench_common PUBLIC proximity)
target_include_directories(vpprox_bench_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
vpprox_set_warnings(vpprox_bench_common)

add_executable(vpprox_bench vpprox_bench.cpp)
target_link_libraries(vpprox_bench PRIVATE vpprox_bench_common proximity benchmark::benchmark)
vpprox_set_warnings(vpprox_bench)

# Part 2 (simulated Panda) needs the ray-cast sensors in the sim library.
get_target_property(_vpprox_sim_sources sim SOURCES)
if("vpSimProximitySensors.cpp" IN_LIST _vpprox_sim_sources)
  target_sources(vpprox_bench PRIVATE vpprox_bench_sim.cpp vpBenchBareBullet.cpp)
  target_link_libraries(vpprox_bench PRIVATE sim PkgConfig::BULLET)
  target_include_directories(vpprox_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/casestudy/include)
  target_compile_definitions(vpprox_bench PRIVATE VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_BENCH_SIM=1)
  # vpCsvLog (the runner's CSV writer): from the casestudy library when it has it.
  get_target_property(_vpprox_cs_sources casestudy SOURCES)
  if("vpCsvLog.cpp" IN_LIST _vpprox_cs_sources)
    target_link_libraries(vpprox_bench PRIVATE casestudy)
    if("vpCaseRunner.cpp" IN_LIST _vpprox_cs_sources)
      target_compile_definitions(vpprox_bench PRIVATE VPPROX_BENCH_RUNCASE=1)  # BM_RunCase: the real runner
    endif()
  else()
    target_sources(vpprox_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/casestudy/vpCsvLog.cpp)
  endif()
else()
  message(STATUS "vpprox_bench: sim has no vpSimProximitySensors yet, part 2 (closed loop) not built")
endif()

if(VPPROX_BUILD_TESTS)
  # No filter: every benchmark runs (10 ms each, or its fixed iterations: a few whole runs).
  add_test(NAME bench_smoke COMMAND vpprox_bench --benchmark_min_time=0.01)
  set_tests_properties(bench_smoke PROPERTIES TIMEOUT 300)
  add_test(NAME bench_check COMMAND vpprox_bench --check-only)
  if(COMMAND vpprox_add_gtest)
    find_package(GTest REQUIRED)  # imported targets are directory-scoped
    include(GoogleTest)
    vpprox_add_gtest(test_bench_equal SOURCES test_bench_equal.cpp LIBS vpprox_bench_common)
  endif()
endif()

# Issue 20: the peer a user would pick instead, MuJoCo (Debian's libmujoco-dev, installed by
# scripts/setup.sh). Optional: without it everything above still builds. vpprox_bench_peer times
# Bullet (ours) and MuJoCo side by side; test_bench_mujoco checks first that both simulate the
# same system (forward kinematics, rangefinder readings, case I joint trajectories).
set(_vpprox_mujoco "")
find_package(mujoco QUIET)
if(TARGET mujoco::mujoco)
  # Debian's 2.2.2 package lists /usr/include/libqhull_r/ among the target's include directories
  # without shipping it, which CMake refuses: keep only the directories that exist.
  get_target_property(_mj_inc mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
  set(_mj_inc_ok "")
  foreach(_d IN LISTS _mj_inc)
    if(EXISTS "${_d}")
      list(APPEND _mj_inc_ok "${_d}")
    endif()
  endforeach()
  set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mj_inc_ok}")
  set(_vpprox_mujoco mujoco::mujoco)
else()
  find_path(VPPROX_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(VPPROX_MUJOCO_LIBRARY mujoco)
  if(VPPROX_MUJOCO_INCLUDE_DIR AND VPPROX_MUJOCO_LIBRARY)
    add_library(vpprox_mujoco INTERFACE)
    target_include_directories(vpprox_mujoco INTERFACE ${VPPROX_MUJOCO_INCLUDE_DIR})
    target_link_libraries(vpprox_mujoco INTERFACE ${VPPROX_MUJOCO_LIBRARY})
    set(_vpprox_mujoco vpprox_mujoco)
  endif()
endif()
get_target_property(_vpprox_cs_sources2 casestudy SOURCES)
if(_vpprox_mujoco AND "vpClosedLoop.cpp" IN_LIST _vpprox_cs_sources2)
  message(STATUS "bench: MuJoCo found, the MuJoCo baseline and vpprox_bench_peer are built")
  add_library(vpprox_bench_mujoco STATIC vpBenchMujoco.cpp vpBenchMujocoPlant.cpp)
  target_link_libraries(vpprox_bench_mujoco PUBLIC casestudy sim proximity ${_vpprox_mujoco})
  target_include_directories(vpprox_bench_mujoco PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/src/casestudy/include)
  vpprox_set_warnings(vpprox_bench_mujoco)

  add_executable(vpprox_bench_peer vpprox_bench_peer.cpp vpBenchBareBullet.cpp)
  target_link_libraries(vpprox_bench_peer PRIVATE vpprox_bench_mujoco casestudy sim proximity PkgConfig::BULLET benchmark::benchmark)
  target_compile_definitions(vpprox_bench_peer PRIVATE VPPROX_DATA_DIR="${VPPROX_DATA_DIR}" VPPROX_CONFIG_DIR="${VPPROX_CONFIG_DIR}")
  vpprox_set_warnings(vpprox_bench_peer)
  if(VPPROX_BUILD_TESTS AND COMMAND vpprox_add_gtest)
    find_package(GTest REQUIRED)
    include(GoogleTest)
    vpprox_add_gtest(test_bench_mujoco SOURCES test_bench_mujoco.cpp LIBS vpprox_bench_mujoco casestudy sim)
    add_test(NAME bench_peer_smoke COMMAND vpprox_bench_peer --benchmark_min_time=0.01)  # every benchmark
    set_tests_properties(bench_peer_smoke PROPERTIES TIMEOUT 300)
  endif()
else()
  message(STATUS "bench: no MuJoCo (libmujoco-dev), the MuJoCo baseline and vpprox_bench_peer are not built")
endif()
