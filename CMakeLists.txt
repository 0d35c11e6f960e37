# SPDX-License-Identifier: MIT
cmake_minimum_required(VERSION 3.20)
project(cmglab VERSION 0.1.0 LANGUAGES C CXX)  # C: the reference firmware (devices/firmware)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "" FORCE)
endif()

option(CMGLAB_BUILD_GUI "Build the Qt GUI (widgets/ and the GUI part of app/)" ON)
option(CMGLAB_BUILD_TESTS "Build the tests" ON)
set(CMGLAB_SKIP "" CACHE STRING
    "Development aid: parts to leave out of the build (e.g. \"ident;picosat;gui;devices\")")
option(CMGLAB_BUILD_BENCH "Build the benchmarks" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
# CI (scripts/test.sh) turns this on, so that a new warning fails the build; off by default so
# that a newer compiler's new warnings do not stop a lab from building a release.
option(CMGLAB_WERROR "Treat compiler warnings as errors" OFF)
if(CMGLAB_WERROR)
  add_compile_options(-Werror)
endif()
include(cmake/CmglabSanitizers.cmake)  # CMGLAB_SANITIZE (scripts/sanitize.sh)

# Where the rig files and sequences live; the binaries also look next to themselves and
# in $CMGLAB_RESOURCES (see core/resources/resource_paths.h).
set(CMGLAB_RESOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/resources")

find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)

add_subdirectory(core)
include(cmake/CmglabBuildInfo.cmake)  # cmg_build_info: --version (core/common/build_info.h)
if(NOT "devices" IN_LIST CMGLAB_SKIP)
  add_subdirectory(devices)
endif()
if("gui" IN_LIST CMGLAB_SKIP)
  set(CMGLAB_BUILD_GUI OFF)
endif()
if(CMGLAB_BUILD_GUI)
  find_package(Qt5 5.15 REQUIRED COMPONENTS Core Gui Widgets Svg DataVisualization Test)
  pkg_check_modules(QWT REQUIRED IMPORTED_TARGET Qt5Qwt6)
  add_subdirectory(widgets)
endif()
add_subdirectory(app)
# The Python module cmglab (python/, docs/python.md). AUTO: built when python3-pybind11,
# python3-dev and python3-numpy are found; ON: their absence is an error (CI, scripts/test.sh);
# OFF: not built. Before the install rules (the package recommends python3-numpy when it ships
# the module) and the tests (the packaging test imports the installed module).
set(CMGLAB_BUILD_PYTHON AUTO CACHE STRING
    "Build the Python module cmglab (python/; needs python3-pybind11, python3-dev): AUTO|ON|OFF")
set_property(CACHE CMGLAB_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
if(CMGLAB_BUILD_TESTS)
  enable_testing()  # before python/, which registers its pytest tests with ctest
endif()
if(CMGLAB_BUILD_PYTHON AND NOT "python" IN_LIST CMGLAB_SKIP)
  add_subdirectory(python)
endif()
# install() rules, desktop integration, man pages and the Debian package (CPack).
include(cmake/CmglabInstall.cmake)

if(CMGLAB_BUILD_TESTS)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
