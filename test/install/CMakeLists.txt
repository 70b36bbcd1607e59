# SPDX-License-Identifier: GPL-2.0-or-later
# The installed package as a user meets it (issue 19): each test installs this build (or a shared
# build of the sources) into its own temporary prefix and uses it; see install_and_consume.cmake.
#   install_and_consume    find_package(visp_proximity), no components: consumer + installed example
#   install_proximity_only COMPONENTS proximity with OpenCV and yaml-cpp disabled
#   install_pkgconfig      pkg-config --cflags --libs visp_proximity; --static --libs visp_proximity_sim
#   install_tools          the installed vpprox_case from another folder, after moving the prefix
#   install_shared         BUILD_SHARED_LIBS=ON (the libraries only), SONAME, consumer against it
#   package_deb            cpack -G DEB, the .deb's file list
get_target_property(_vpprox_launcher proximity CXX_COMPILER_LAUNCHER)
if(NOT _vpprox_launcher)
  set(_vpprox_launcher "${CMAKE_CXX_COMPILER_LAUNCHER}")
endif()
function(vpprox_install_test name mode)
  add_test(NAME ${name}
    COMMAND ${CMAKE_COMMAND}
      -DMODE=${mode}
      -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
      -DCONSUMER_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
      -DCONSUMER_PROXIMITY_SRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer_proximity
      -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/${name}
      -DVERSION=${PROJECT_VERSION}
      -DSOVERSION=${VPPROX_SOVERSION}
      -DCXX=${CMAKE_CXX_COMPILER}
      -DCASE_EXE=$<TARGET_FILE:vpprox_case>
      -DLAUNCHER=${_vpprox_launcher}
      -DSANITIZE=${VPPROX_SANITIZE}
      -P ${CMAKE_CURRENT_SOURCE_DIR}/install_and_consume.cmake)
  set_tests_properties(${name} PROPERTIES TIMEOUT 900 ${ARGN})
endfunction()
vpprox_install_test(install_and_consume all RUN_SERIAL TRUE)
vpprox_install_test(install_proximity_only proximity)
vpprox_install_test(install_pkgconfig pkgconfig)
vpprox_install_test(install_tools tools)
# Not in the sanitizer build: the shared build compiles its own, uninstrumented libraries, and the
# package's content does not depend on the instrumentation (the Release pass of CI runs both).
if(NOT VPPROX_SANITIZE)
  vpprox_install_test(install_shared shared RUN_SERIAL TRUE)
  vpprox_install_test(package_deb deb)
endif()
