# SPDX-License-Identifier: GPL-2.0-or-later
# API documentation of the installed headers (include/visp_proximity, without detail/: the kernels
# behind the classes are not a public API) with Doxygen from Debian's `doxygen` package:
#   cmake --build build --target doc        -> build/docs/html/index.html
# Every warning is an error (WARN_AS_ERROR = FAIL_ON_WARNINGS: all warnings listed, then exit 1) and
# an undocumented public class or function is a warning; the ctest `doc_warnings` runs the same.
find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "doxygen not found: no `doc` target (apt-get install doxygen)")
  return()
endif()
# The main page: docs/mainpage.md.in with the equation map of docs/equations.md (everything after its
# title), so that the two never differ. Class names lose their code quotes there, so that Doxygen
# links them.
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/equations.md")
file(READ "${CMAKE_CURRENT_SOURCE_DIR}/equations.md" _equations)
string(FIND "${_equations}" "\n" _eol)
if(NOT _equations MATCHES "^# Paper equations" OR _eol LESS 0)
  message(FATAL_ERROR "docs/equations.md: no title '# Paper equations ...' for the documentation's main page")
endif()
math(EXPR _eol "${_eol} + 1")
string(SUBSTRING "${_equations}" ${_eol} -1 _map)
set(_map "## Paper equations and where they are implemented\n${_map}")
string(REPLACE "\n## Where the printed" "\n### Where the printed" _map "${_map}")
string(REGEX REPLACE "`(vp[A-Za-z]+(::[A-Za-z_]+)?)`" "\\1" VPPROX_EQUATION_MAP "${_map}")
configure_file(mainpage.md.in "${CMAKE_CURRENT_BINARY_DIR}/mainpage.md" @ONLY)
configure_file(Doxyfile.in "${CMAKE_CURRENT_BINARY_DIR}/Doxyfile" @ONLY)
add_custom_target(doc
  COMMAND "${DOXYGEN_EXECUTABLE}" "${CMAKE_CURRENT_BINARY_DIR}/Doxyfile"
  WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
  COMMENT "Doxygen: API documentation in ${CMAKE_CURRENT_BINARY_DIR}/html (warnings are errors)"
  VERBATIM)
if(VPPROX_BUILD_TESTS)
  add_test(NAME doc_warnings COMMAND "${DOXYGEN_EXECUTABLE}" "${CMAKE_CURRENT_BINARY_DIR}/Doxyfile"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(doc_warnings PROPERTIES TIMEOUT 300)
endif()
