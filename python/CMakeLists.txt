# SPDX-License-Identifier: MIT
# The Python module `cmglab` (docs/python.md; pybind11 + numpy from Debian: python3-pybind11,
# python3-numpy, python3-dev), built into <build>/python so that `PYTHONPATH=build/python
# /usr/bin/python3 -c "import cmglab"` works from the build tree, and installed into Debian's
# dist-packages. Always Debian's /usr/bin/python3: the python3 on PATH may be another interpreter
# (pyenv) without python3-numpy.
#
# CMGLAB_BUILD_PYTHON (top-level CMakeLists.txt): AUTO leaves the module out, saying why, when
# something is missing; ON makes that an error (CI must not lose the module's tests silently).
function(cmglab_python_missing what)
  if(CMGLAB_BUILD_PYTHON STREQUAL "AUTO")
    message(STATUS "cmglab Python module: off (${what})")
  else()
    message(FATAL_ERROR "CMGLAB_BUILD_PYTHON=${CMGLAB_BUILD_PYTHON}: ${what} "
                        "(scripts/install-deps.sh --test installs it; or -DCMGLAB_BUILD_PYTHON=OFF)")
  endif()
endfunction()

# A sanitized module cannot be loaded into an unsanitized /usr/bin/python3 (the sanitizer's
# runtime must come first in the process): scripts/sanitize.sh's trees go without it.
if(CMGLAB_SANITIZE)
  cmglab_python_missing("CMGLAB_SANITIZE=${CMGLAB_SANITIZE}: a sanitized module does not load into python3")
  return()
endif()
find_program(CMGLAB_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT CMGLAB_PYTHON3)
  cmglab_python_missing("no /usr/bin/python3")
  return()
endif()
# pybind11's own search for the headers is REQUIRED (a fatal error): look first.
execute_process(COMMAND ${CMGLAB_PYTHON3} -c "import sysconfig; print(sysconfig.get_paths()['include'])"
                OUTPUT_VARIABLE py_include OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT EXISTS "${py_include}/Python.h")
  cmglab_python_missing("no Python.h for ${CMGLAB_PYTHON3}: install python3-dev")
  return()
endif()
set(PYTHON_EXECUTABLE ${CMGLAB_PYTHON3} CACHE FILEPATH "Python for pybind11" FORCE)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  cmglab_python_missing("pybind11 not found: install python3-pybind11 and python3-dev")
  return()
endif()
execute_process(COMMAND ${CMGLAB_PYTHON3} -c "import numpy"
                RESULT_VARIABLE numpy_missing OUTPUT_QUIET ERROR_QUIET)
if(numpy_missing)
  cmglab_python_missing("${CMGLAB_PYTHON3} cannot import numpy: install python3-numpy")
  return()
endif()
message(STATUS "cmglab Python module: on (${CMGLAB_PYTHON3}, Python ${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR})")
# The ABI the module is built for: the package recommends python3 of this minor version.
math(EXPR next_minor "${PYTHON_VERSION_MINOR} + 1")
set(CMGLAB_PYTHON_VERSION ${PYTHON_VERSION_MAJOR}.${PYTHON_VERSION_MINOR} PARENT_SCOPE)
set(CMGLAB_PYTHON_NEXT ${PYTHON_VERSION_MAJOR}.${next_minor} PARENT_SCOPE)

# NO_EXTRAS: no LTO or stripping (the static libraries are shared with the executables).
pybind11_add_module(cmglab_python MODULE NO_EXTRAS cmglab_module.cpp)
set_target_properties(cmglab_python PROPERTIES
  OUTPUT_NAME cmglab
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
target_link_libraries(cmglab_python PRIVATE cmg_sweep cmg_rigs cmg_core ${CMAKE_DL_LIBS})
# The core layers are -fPIC -fno-semantic-interposition (cmake/CmglabLayers.cmake): -Bsymbolic
# binds their calls inside the module as the compiler assumed; --exclude-libs keeps their
# symbols out of the module's dynamic symbol table (only PyInit_cmglab is exported).
target_link_options(cmglab_python PRIVATE -Wl,-Bsymbolic -Wl,--exclude-libs,ALL)
# Debian's path for python3 modules (/usr/lib/python3/dist-packages in the package). The module
# finds the resources at <this>/../../../share/cmglab/resources (core/common/resource_paths.h).
set(CMGLAB_PYTHON_INSTALL_DIR lib/python3/dist-packages CACHE STRING
    "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS cmglab_python LIBRARY DESTINATION ${CMGLAB_PYTHON_INSTALL_DIR})

if(CMGLAB_BUILD_TESTS)
  # One ctest test per pytest function (python_<function without test_>), so that each result
  # shows and counts in CI on its own. The functions are read from the file: a new one is a new
  # test at the next configure.
  set(py_test_file ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_cmglab.py)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${py_test_file})
  file(STRINGS ${py_test_file} py_defs REGEX "^def test_[a-z0-9_]+\\(")
  if(NOT py_defs)
    message(FATAL_ERROR "${py_test_file}: no test functions")
  endif()
  foreach(def IN LISTS py_defs)
    string(REGEX REPLACE "^def (test_[a-z0-9_]+)\\(.*" "\\1" func "${def}")
    string(REGEX REPLACE "^test_" "python_" name "${func}")
    add_test(NAME ${name}
      COMMAND ${CMGLAB_PYTHON3} -m pytest -q -p no:cacheprovider ${py_test_file}::${func})
    set_tests_properties(${name} PROPERTIES
      LABELS "integration;python" TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;CMGLAB_BINARY=$<TARGET_FILE:cmglab>;CMGLAB_SOURCE_DIR=${PROJECT_SOURCE_DIR};CMGLAB_PYTHON=${CMGLAB_PYTHON3};CMGLAB_BUILD_DIR=${CMAKE_BINARY_DIR}")
  endforeach()
endif()
