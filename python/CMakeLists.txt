# SPDX-License-Identifier: GPL-2.0-or-later
# The Python package visp_proximity: the extension visp_proximity._core (pybind11) binding the servo
# library, the simulator and the case-study runner, and the pure-Python __init__.py around it.
#
# Build tree: <build>/python/visp_proximity/ is the importable package (PYTHONPATH=<build>/python).
# Installed: <prefix>/lib/python3/dist-packages/visp_proximity (Debian's layout: /usr/bin/python3
# reads /usr/lib/python3/dist-packages; for another prefix add that folder to PYTHONPATH).
set(VPPROX_PYTHON_INSTALL_DIR "lib/python3/dist-packages" CACHE STRING
    "Folder (relative to the prefix) the Python package visp_proximity is installed in")
set(_pkg "${PROJECT_BINARY_DIR}/python/visp_proximity")

pybind11_add_module(vpprox_python MODULE NO_EXTRAS  # no LTO: a fast link on a shared machine
  src/vpPyModule.cpp
  src/vpPyConvert.cpp
  src/vpPyServo.cpp
  src/vpPySim.cpp
  src/vpPyCase.cpp
)
set_target_properties(vpprox_python PROPERTIES OUTPUT_NAME _core LIBRARY_OUTPUT_DIRECTORY "${_pkg}")
target_link_libraries(vpprox_python PRIVATE casestudy sim proximity ${CMAKE_DL_LIBS})
# The installed module finds <prefix>/share/visp_proximity (config/, data/) from its own folder.
file(RELATIVE_PATH _pymod_to_pkgdata "/${VPPROX_PYTHON_INSTALL_DIR}/visp_proximity" "/${VPPROX_INSTALL_PKGDATADIR}")
target_compile_definitions(vpprox_python PRIVATE VPPROX_PYMOD_TO_PKGDATA="${_pymod_to_pkgdata}")
vpprox_set_warnings(vpprox_python)

# The pure-Python part and the type stubs, copied next to the extension (configure_file reruns
# the configuration when one changes, so the build tree never holds a stale copy).
foreach(f __init__.py _core.pyi py.typed)
  configure_file(visp_proximity/${f} "${_pkg}/${f}" COPYONLY)
endforeach()

install(TARGETS vpprox_python LIBRARY DESTINATION ${VPPROX_PYTHON_INSTALL_DIR}/visp_proximity)
install(FILES visp_proximity/__init__.py visp_proximity/_core.pyi visp_proximity/py.typed
        DESTINATION ${VPPROX_PYTHON_INSTALL_DIR}/visp_proximity)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/examples/python/paper_figure.py
        DESTINATION ${VPPROX_INSTALL_PKGDATADIR}/examples/python)

if(VPPROX_BUILD_TESTS)
  # The C++ side of test_reference.py: the same calls, their results printed exactly.
  add_executable(vpprox_python_reference tests/vpPyReference.cpp)
  target_link_libraries(vpprox_python_reference PRIVATE sim proximity)
  vpprox_set_warnings(vpprox_python_reference)
  # pytest from Debian (python3-pytest) run by the module's interpreter, on the build tree's
  # package. Skipped (exit 77) when pytest is missing.
  set(_pyenv "PYTHONPATH=${PROJECT_BINARY_DIR}/python" "VPPROX_BINARY_DIR=${PROJECT_BINARY_DIR}"
             "VPPROX_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "VPPROX_CASE_EXE=$<TARGET_FILE:vpprox_case>"
             "VPPROX_SWEEP_EXE=$<TARGET_FILE:vpprox_sweep>"
             "VPPROX_REFERENCE_EXE=$<TARGET_FILE:vpprox_python_reference>" "PYTHONDONTWRITEBYTECODE=1")
  if(VPPROX_SANITIZE MATCHES "address")
    # An instrumented extension in an uninstrumented interpreter: the ASan runtime must be loaded
    # first (docs/python.md), and libstdc++ with it: python3 does not link libstdc++, and ASan's
    # __cxa_throw interceptor, set up at start, aborts on the first C++ exception without it.
    # CPython's own allocations are not leaks of ours: leak checking off.
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libasan.so OUTPUT_VARIABLE _asan
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    execute_process(COMMAND ${CMAKE_CXX_COMPILER} -print-file-name=libstdc++.so OUTPUT_VARIABLE _stdcxx
                    OUTPUT_STRIP_TRAILING_WHITESPACE)
    list(APPEND _pyenv "LD_PRELOAD=${_asan}:${_stdcxx}" "ASAN_OPTIONS=detect_leaks=0")
  endif()
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/python/tests/run_pytest.py
                   ${PROJECT_SOURCE_DIR}/python/tests)
  set_tests_properties(python_pytest PROPERTIES ENVIRONMENT "${_pyenv}" SKIP_RETURN_CODE 77 TIMEOUT 900)
  # The example as the documentation runs it (the figure into the test's folder); exit 3 when
  # matplotlib is missing: reported as skipped.
  add_test(NAME python_example_paper_figure
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/paper_figure.py
                   -o ${CMAKE_CURRENT_BINARY_DIR}/paper_figure.png)
  set_tests_properties(python_example_paper_figure PROPERTIES ENVIRONMENT "${_pyenv}" SKIP_RETURN_CODE 3 TIMEOUT 300)
  # The shipped stubs (_core.pyi) are those the module's signatures generate now.
  add_test(NAME python_stubs_current
           COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/python/tools/gen_stubs.py --check
                   ${PROJECT_SOURCE_DIR}/python/visp_proximity/_core.pyi)
  set_tests_properties(python_stubs_current PROPERTIES ENVIRONMENT "${_pyenv}")
endif()
