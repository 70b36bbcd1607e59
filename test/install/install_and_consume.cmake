# SPDX-License-Identifier: GPL-2.0-or-later
# cmake -P script of the install tests (test/install/CMakeLists.txt): installs BUILD_DIR (or a
# shared build of SOURCE_DIR) into WORK_DIR/prefix and uses it as a user would. MODE:
#   all        find_package(visp_proximity) with no components: the consumer and the installed example
#   proximity  COMPONENTS proximity with OpenCV and yaml-cpp disabled (ViSP + Eigen only); sim
#              refused there when required, reported missing when optional
#   pkgconfig  a program compiled with `pkg-config --cflags --libs visp_proximity` alone, and the
#              consumer with `pkg-config --cflags --static --libs visp_proximity_sim`
#   shared     SOURCE_DIR built with BUILD_SHARED_LIBS=ON (the two libraries only), installed; the
#              consumer and the example against it, the sim component without yaml-cpp
#   tools      the installed vpprox_case, run from another directory after moving the prefix, finds
#              the installed paper.yaml and, through its relative robot.model_file, the installed data
#   deb        cpack -G DEB of BUILD_DIR; dpkg-deb -c lists the expected files
file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
set(prefix "${WORK_DIR}/prefix")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "command failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  set(last_output "${out}" PARENT_SCOPE)
  set(last_error "${err}" PARENT_SCOPE)
endfunction()
function(expect_output pattern what)
  if(NOT last_output MATCHES "${pattern}")
    message(FATAL_ERROR "${what}: no '${pattern}' in\n${last_output}")
  endif()
endfunction()

# A sanitized build installs instrumented static libraries: the consumer must link the runtime too.
set(san_flags)
if(SANITIZE)
  set(san_flags "-DCMAKE_CXX_FLAGS=-fsanitize=${SANITIZE}" "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=${SANITIZE}")
endif()
set(launcher)
if(LAUNCHER)
  set(launcher "-DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER}")
endif()

if(MODE STREQUAL "shared")
  set(san_flags)  # its own, uninstrumented libraries
  run(${CMAKE_COMMAND} -S "${SOURCE_DIR}" -B "${WORK_DIR}/shared-build" -DCMAKE_BUILD_TYPE=Release
      -DBUILD_SHARED_LIBS=ON -DVPPROX_BUILD_TOOLS=OFF -DVPPROX_BUILD_TESTS=OFF -DVPPROX_BUILD_BENCH=OFF ${launcher})
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/shared-build" -j 2 --target proximity sim)
  run(${CMAKE_COMMAND} --install "${WORK_DIR}/shared-build" --prefix "${prefix}")
elseif(NOT MODE STREQUAL "deb")
  run(${CMAKE_COMMAND} --install "${BUILD_DIR}" --prefix "${prefix}")
  if(NOT EXISTS "${prefix}/lib/cmake/visp_proximity/visp_proximityConfigVersion.cmake")
    message(FATAL_ERROR "no version file installed")
  endif()
endif()

if(MODE STREQUAL "all" OR MODE STREQUAL "shared")
  set(extra)
  if(MODE STREQUAL "shared")
    set(extra -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON)  # private to the shared sim library
  endif()
  run(${CMAKE_COMMAND} -S "${CONSUMER_SRC}" -B "${WORK_DIR}/consumer-build"
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${san_flags} ${extra} ${launcher})
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build" -j 2)
  if(MODE STREQUAL "shared")
    # The libraries are shared, with the SOVERSION, and the consumer is linked against them.
    file(GLOB sos "${prefix}/lib/libvisp_proximity.so.*" "${prefix}/lib/libvisp_proximity_sim.so.*")
    list(LENGTH sos n)
    if(n LESS 2 OR EXISTS "${prefix}/lib/libvisp_proximity.a")
      message(FATAL_ERROR "shared build: expected libvisp_proximity{,_sim}.so.<version> and no .a, got ${sos}")
    endif()
    run(readelf -d "${WORK_DIR}/consumer-build/consumer")
    expect_output("NEEDED.*libvisp_proximity_sim\\.so\\.${SOVERSION}]" "consumer's dynamic section")
    expect_output("NEEDED.*libvisp_proximity\\.so\\.${SOVERSION}]" "consumer's dynamic section")
    run(readelf -d "${prefix}/lib/libvisp_proximity.so.${VERSION}")
    expect_output("SONAME.*libvisp_proximity\\.so\\.${SOVERSION}]" "libvisp_proximity's SONAME")
    set(ENV{LD_LIBRARY_PATH} "${prefix}/lib")
  endif()
  run("${WORK_DIR}/consumer-build/consumer")
  message(STATUS "consumer output:\n${last_output}")
  expect_output("consumer: ok" "consumer")
  # The installed example, built out of the tree: converges on case I (exit code 0).
  run("${WORK_DIR}/consumer-build/servo_on_robot" --csv "${WORK_DIR}/servo_on_robot.csv")
  message(STATUS "servo_on_robot output:\n${last_output}")
  if(MODE STREQUAL "all")
    # The installed examples as a project of their own (their installed CMakeLists.txt), as
    # docs/installing.md says; getting_started converges on case I (exit code 0).
    run(${CMAKE_COMMAND} -S "${prefix}/share/visp_proximity/examples" -B "${WORK_DIR}/examples-build"
        -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${san_flags} ${launcher})
    run(${CMAKE_COMMAND} --build "${WORK_DIR}/examples-build" -j 2)
    run("${WORK_DIR}/examples-build/getting_started")
    message(STATUS "getting_started output:\n${last_output}")
    expect_output("on the simulated Panda" "getting_started")
  endif()
elseif(MODE STREQUAL "proximity")
  run(${CMAKE_COMMAND} -S "${CONSUMER_PROXIMITY_SRC}" -B "${WORK_DIR}/consumer-build"
      -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_BUILD_TYPE=Release ${san_flags} ${launcher}
      -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON -DCMAKE_DISABLE_FIND_PACKAGE_yaml-cpp=ON)
  run(${CMAKE_COMMAND} --build "${WORK_DIR}/consumer-build" -j 2)
  run("${WORK_DIR}/consumer-build/consumer_proximity" "${VERSION}")
  message(STATUS "consumer_proximity output:\n${last_output}")
  expect_output("consumer_proximity: ok" "consumer_proximity")
  # Asking for the simulator without OpenCV must fail, naming the component and the dependency.
  file(WRITE "${WORK_DIR}/sim-without-opencv/CMakeLists.txt"
       "cmake_minimum_required(VERSION 3.16)\nproject(p LANGUAGES CXX)\nfind_package(visp_proximity REQUIRED COMPONENTS sim)\n")
  execute_process(COMMAND ${CMAKE_COMMAND} -S "${WORK_DIR}/sim-without-opencv" -B "${WORK_DIR}/sim-without-opencv/b"
                          -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(rc EQUAL 0 OR NOT err MATCHES "sim needs OpenCV")
    message(FATAL_ERROR "COMPONENTS sim without OpenCV: expected a failure naming OpenCV (rc ${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "COMPONENTS sim without OpenCV refused, as expected")
  # ... and as an optional component it is only reported missing: the servo library stays usable.
  file(WRITE "${WORK_DIR}/optional-sim/CMakeLists.txt"
       "cmake_minimum_required(VERSION 3.16)\nproject(p LANGUAGES CXX)\n"
       "find_package(visp_proximity REQUIRED COMPONENTS proximity OPTIONAL_COMPONENTS sim)\n"
       "if(NOT visp_proximity_proximity_FOUND OR visp_proximity_sim_FOUND OR NOT TARGET visp_proximity::proximity\n"
       "   OR TARGET visp_proximity::sim)\n  message(FATAL_ERROR \"optional sim without OpenCV: wrong result\")\nendif()\n")
  run(${CMAKE_COMMAND} -S "${WORK_DIR}/optional-sim" -B "${WORK_DIR}/optional-sim/b" -DCMAKE_PREFIX_PATH=${prefix}
      -DCMAKE_DISABLE_FIND_PACKAGE_OpenCV=ON)
  message(STATUS "OPTIONAL_COMPONENTS sim without OpenCV: proximity found, sim not, as expected")
elseif(MODE STREQUAL "pkgconfig")
  set(ENV{PKG_CONFIG_PATH} "${prefix}/lib/pkgconfig")
  run(pkg-config --modversion visp_proximity)
  string(STRIP "${last_output}" v)
  if(NOT v STREQUAL VERSION)
    message(FATAL_ERROR "pkg-config --modversion visp_proximity: '${v}', expected ${VERSION}")
  endif()
  run(pkg-config --cflags --libs visp_proximity)
  string(STRIP "${last_output}" flags)
  message(STATUS "pkg-config --cflags --libs visp_proximity: ${flags}")
  separate_arguments(flags UNIX_COMMAND "${flags}")
  set(cxxflags -O1)
  if(SANITIZE)
    list(APPEND cxxflags -fsanitize=${SANITIZE})
  endif()
  run(${CXX} ${cxxflags} "${CONSUMER_PROXIMITY_SRC}/main.cpp" -o "${WORK_DIR}/consumer_pc" ${flags})
  run("${WORK_DIR}/consumer_pc" "${VERSION}")
  message(STATUS "consumer (pkg-config) output:\n${last_output}")
  expect_output("consumer_proximity: ok" "consumer (pkg-config)")
  run(pkg-config --exists --print-errors visp_proximity_sim)
  # The simulator as docs/installing.md says: the libraries are static by default, so its private
  # dependencies (Bullet, yaml-cpp) are linked too, with --static.
  run(pkg-config --cflags --static --libs visp_proximity_sim)
  string(STRIP "${last_output}" simflags)
  message(STATUS "pkg-config --cflags --static --libs visp_proximity_sim: ${simflags}")
  separate_arguments(simflags UNIX_COMMAND "${simflags}")
  run(${CXX} ${cxxflags} "-DPANDA_MODEL=\"${prefix}/share/visp_proximity/data/panda.yaml\""
      "${CONSUMER_SRC}/main.cpp" -o "${WORK_DIR}/consumer_sim_pc" ${simflags})
  set(ENV{VISP_PROXIMITY_DATA_DIR} "${prefix}/share/visp_proximity/data")  # no CMake package to tell it here
  run("${WORK_DIR}/consumer_sim_pc")
  unset(ENV{VISP_PROXIMITY_DATA_DIR})
  message(STATUS "consumer (pkg-config, sim) output:\n${last_output}")
  expect_output("consumer: ok" "consumer (pkg-config, sim)")
elseif(MODE STREQUAL "tools")
  # The installed files alone must make the run: the installed paper.yaml points its model file to
  # a copy that exists only in the installed data folder; the prefix is moved after installation.
  set(pkg "${prefix}/share/visp_proximity")
  file(COPY_FILE "${pkg}/data/panda.yaml" "${pkg}/data/panda_installed_only.yaml")
  file(READ "${pkg}/config/paper.yaml" cfg)
  string(REPLACE "model_file: data/panda.yaml" "model_file: data/panda_installed_only.yaml" cfg2 "${cfg}")
  if(cfg2 STREQUAL cfg)
    message(FATAL_ERROR "installed paper.yaml: no 'model_file: data/panda.yaml' to redirect")
  endif()
  file(WRITE "${pkg}/config/paper.yaml" "${cfg2}")
  file(RENAME "${prefix}" "${WORK_DIR}/moved")
  set(prefix "${WORK_DIR}/moved")
  set(pkg "${prefix}/share/visp_proximity")
  file(MAKE_DIRECTORY "${WORK_DIR}/elsewhere")
  foreach(f bin/vpprox_case bin/vpprox_stability_map bin/vpprox_sweep share/visp_proximity/scripts/plot_results.py
            share/visp_proximity/scripts/plot_sweep.py share/visp_proximity/scripts/make_report.py
            share/visp_proximity/config/sweeps/theta.yaml share/visp_proximity/examples/servo_on_robot.cpp
            share/visp_proximity/examples/getting_started.cpp share/visp_proximity/examples/CMakeLists.txt
            share/doc/visp_proximity/README.md share/doc/visp_proximity/docs/cli.md
            share/doc/visp_proximity/docs/configuration.md share/doc/visp_proximity/docs/sweeps/theta.md)
    if(NOT EXISTS "${prefix}/${f}")
      message(FATAL_ERROR "not installed: ${f}")
    endif()
  endforeach()
  # The installed README and pages link only to installed files (the ctest docs_links' checks).
  if(EXISTS /usr/bin/python3)
    run(/usr/bin/python3 "${SOURCE_DIR}/test/scripts/test_docs_links.py" "${prefix}/share/doc/visp_proximity")
  endif()
  execute_process(COMMAND "${prefix}/bin/vpprox_case" --version OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0 OR NOT out MATCHES "visp_proximity\\) ${VERSION}")
    message(FATAL_ERROR "vpprox_case --version (${rc}): ${out}")
  endif()
  execute_process(COMMAND "${prefix}/bin/vpprox_case" --help OUTPUT_VARIABLE out RESULT_VARIABLE rc)
  if(NOT out MATCHES "${pkg}/config/paper.yaml")
    message(FATAL_ERROR "installed vpprox_case --help: the default --config is not ${pkg}/config/paper.yaml:\n${out}")
  endif()
  execute_process(COMMAND "${prefix}/bin/vpprox_case" --case 1 --array minimal --law new -o out -q
                          --set control.duration_s=1.0
                  WORKING_DIRECTORY "${WORK_DIR}/elsewhere" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0 OR NOT EXISTS "${WORK_DIR}/elsewhere/out/summary.csv"
     OR NOT EXISTS "${WORK_DIR}/elsewhere/out/case1-minimal-new.csv")
    message(FATAL_ERROR "installed vpprox_case from another folder (${rc}):\n${out}\n${err}")
  endif()
  message(STATUS "installed vpprox_case ran from ${WORK_DIR}/elsewhere with ${pkg}/config/paper.yaml")
  # The developer's form is unchanged: the build tree's vpprox_case uses the source tree's config,
  # where the installed-only model file does not exist.
  if(EXISTS "${SOURCE_DIR}/data/panda_installed_only.yaml")
    message(FATAL_ERROR "the source tree must not hold panda_installed_only.yaml")
  endif()
  execute_process(COMMAND "${CASE_EXE}" --help OUTPUT_VARIABLE out)
  if(NOT out MATCHES "${SOURCE_DIR}/config/paper.yaml")
    message(FATAL_ERROR "build-tree vpprox_case --help: the default --config is not the source tree's:\n${out}")
  endif()
  # The installed scripts run from their installed place.
  if(EXISTS /usr/bin/python3)
    run(/usr/bin/python3 "${pkg}/scripts/make_report.py" --help)
  endif()
elseif(MODE STREQUAL "deb")
  run(${CMAKE_COMMAND} -E chdir "${WORK_DIR}" cpack -G DEB --config "${BUILD_DIR}/CPackConfig.cmake" -B "${WORK_DIR}")
  file(GLOB debs "${WORK_DIR}/*.deb")
  list(LENGTH debs n)
  if(NOT n EQUAL 1)
    message(FATAL_ERROR "cpack -G DEB: expected one .deb in ${WORK_DIR}, got '${debs}'")
  endif()
  run(dpkg-deb -c ${debs})
  set(listing "${last_output}")
  message(STATUS "${debs}:\n${listing}")
  run(dpkg-deb -f ${debs} Package Version License Depends)
  message(STATUS "control:\n${last_output}")
  expect_output("Version: ${VERSION}" "the .deb's control")
  set(last_output "${listing}")
  foreach(f usr/lib/libvisp_proximity.a usr/lib/libvisp_proximity_sim.a
            usr/include/visp_proximity/vpServoProximity.h usr/include/visp_proximity/version.h
            usr/include/visp_proximity/sim/vpRobotPandaSim.h
            usr/lib/cmake/visp_proximity/visp_proximityConfig.cmake
            usr/lib/cmake/visp_proximity/visp_proximityConfigVersion.cmake
            usr/lib/cmake/visp_proximity/visp_proximity_proximityTargets.cmake
            usr/lib/cmake/visp_proximity/visp_proximity_simTargets.cmake
            usr/lib/pkgconfig/visp_proximity.pc usr/lib/pkgconfig/visp_proximity_sim.pc
            usr/bin/vpprox_case usr/bin/vpprox_stability_map usr/bin/vpprox_sweep
            usr/share/visp_proximity/config/paper.yaml usr/share/visp_proximity/config/sweeps/theta.yaml
            usr/share/visp_proximity/data/panda.yaml usr/share/visp_proximity/examples/servo_on_robot.cpp
            usr/share/visp_proximity/examples/CMakeLists.txt usr/share/doc/visp_proximity/docs/configuration.md
            usr/share/visp_proximity/scripts/plot_results.py usr/share/visp_proximity/scripts/plot_sweep.py
            usr/share/visp_proximity/scripts/make_report.py usr/share/doc/visp_proximity/LICENSE
            usr/share/doc/visp_proximity/copyright)
    string(REPLACE "." "\\." re "${f}")
    expect_output("\\./${re}\n" "dpkg-deb -c")
  endforeach()
else()
  message(FATAL_ERROR "unknown MODE '${MODE}'")
endif()
