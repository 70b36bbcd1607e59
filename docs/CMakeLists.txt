# SPDX-License-Identifier: GPL-2.0-or-later
# The documentation: the markdown reference (README.md, docs/*.md), installed with the package, its
# checks, and the API documentation of the installed headers (include/visp_proximity, without the
# private kernels) with Doxygen from Debian's `doxygen` package:
#   cmake --build build --target doc        -> build/docs/html/index.html (installed when built)
# Every warning is an error (WARN_AS_ERROR = FAIL_ON_WARNINGS: all warnings listed, then exit 1) and
# an undocumented public class or function is a warning; the ctest `doc_warnings` runs the same.
# Formulas are rendered by MathJax from Debian's libjs-mathjax (offline, no CDN).

# The reference pages (every docs/*.md, linked from the README: ctest docs_links), beside LICENSE and
# README.md (the top-level CMakeLists.txt), so that the README's links hold in the installed tree.
file(GLOB _vpprox_pages CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*.md")
install(FILES ${_vpprox_pages} DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity/docs)
# The shipped results the pages link to: summaries, certificates and figures (PNG; the PDFs and the
# sampled domain.csv stay in the repository).
install(DIRECTORY sweeps domains calibration DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity/docs
        FILES_MATCHING PATTERN "*.md" PATTERN "*.png" PATTERN "*.yaml")
# The getting-started code (README, the API main page) as an installed example, with the
# examples' own CMakeLists.txt: a user builds share/visp_proximity/examples as a project.
install(FILES examples/getting_started.cpp examples/CMakeLists.txt DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/examples)
# ... and beside the pages, where the README links it.
install(FILES examples/getting_started.cpp DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity/docs/examples)

if(VPPROX_BUILD_TESTS)
  # The getting-started code compiles against the libraries and converges on the paper's case I.
  add_executable(docs_getting_started examples/getting_started.cpp)
  target_link_libraries(docs_getting_started PRIVATE proximity sim)
  vpprox_set_warnings(docs_getting_started)
  add_test(NAME docs_getting_started COMMAND docs_getting_started)
  set_tests_properties(docs_getting_started PROPERTIES TIMEOUT 120)
  # Every relative link of README.md and docs/*.md resolves, every page is linked from the README,
  # and the README's C++ is the compiled getting-started code.
  if(EXISTS /usr/bin/python3)
    add_test(NAME docs_links COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/scripts/test_docs_links.py
                                     ${PROJECT_SOURCE_DIR})
  endif()
endif()

find_package(Doxygen QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "doxygen not found: no `doc` target (apt-get install doxygen)")
  return()
endif()
set(VPPROX_MATHJAX_DIR /usr/share/javascript/mathjax CACHE PATH "MathJax 2 (Debian's libjs-mathjax) for the API documentation")
if(NOT EXISTS "${VPPROX_MATHJAX_DIR}/MathJax.js")
  message(STATUS "MathJax not found in ${VPPROX_MATHJAX_DIR}: no `doc` target (apt-get install libjs-mathjax)")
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
# The HTML, when `doc` was built before `cmake --install` (CI builds it; the Debian package then
# holds it): share/doc/visp_proximity/html.
install(DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/html" DESTINATION ${CMAKE_INSTALL_DATADIR}/doc/visp_proximity OPTIONAL)
if(VPPROX_BUILD_TESTS)
  add_test(NAME doc_warnings COMMAND "${DOXYGEN_EXECUTABLE}" "${CMAKE_CURRENT_BINARY_DIR}/Doxyfile"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(doc_warnings PROPERTIES TIMEOUT 300)
endif()
