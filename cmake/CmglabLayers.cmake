# SPDX-License-Identifier: MIT
# cmglab_layer(<target> PATHS <path>...): makes <target> (a library of core/) a layer that sees
# only its own headers and those of the layers it links.
#
# <target>'s include directory is ${CMAKE_BINARY_DIR}/layers/<target>, a tree holding nothing but
# symbolic links to PATHS (folders or files, relative to the source root, e.g. core/runtime). No
# library of core/ has the source root itself on its include path, so a source file of a layer can
# find a header only when the layer owns it or links (directly or through its dependencies) the
# layer that owns it: `#include "core/recorder/recorder.h"` in core/runtime fails with "No such
# file" at the first build. The table of allowed dependencies is then the target_link_libraries of
# core/CMakeLists.txt, and tests/unit/structure checks it against the table docs/design.md shows.
function(cmglab_layer target)
  cmake_parse_arguments(L "" "" "PATHS" ${ARGN})
  set(root ${CMAKE_BINARY_DIR}/layers/${target})
  # Rebuilt on every configure: a path a layer no longer owns must not stay visible.
  file(REMOVE_RECURSE ${root})
  foreach(path IN LISTS L_PATHS)
    if(NOT EXISTS ${PROJECT_SOURCE_DIR}/${path})
      message(FATAL_ERROR "cmglab_layer(${target}): ${path} does not exist")
    endif()
    get_filename_component(parent ${root}/${path} DIRECTORY)
    file(MAKE_DIRECTORY ${parent})
    file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${path} ${root}/${path} SYMBOLIC)
  endforeach()
  # The layer's own sources see its folders; a layer linking it sees them too. Every other
  # consumer (devices, widgets, app, tests: above core) sees the source root, as before the
  # split, so that their command lines and ccache entries do not change with the layering.
  set_property(TARGET ${target} PROPERTY CMGLAB_LAYER ON)
  # Position-independent code (-fPIC instead of the toolchain's default -fPIE): the Python module
  # (python/) links these static libraries into a shared object. -fno-semantic-interposition
  # keeps what -fPIE allowed: calls to a function of the same library bind to it and may be
  # inlined (no interposition through the PLT), so the executables' code does not get slower
  # (docs/PERFORMANCE.md, "Position-independent core"). The module is linked -Bsymbolic to match.
  set_property(TARGET ${target} PROPERTY POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${target} PRIVATE
    $<$<COMPILE_LANG_AND_ID:CXX,GNU,Clang>:-fno-semantic-interposition>
    $<$<COMPILE_LANG_AND_ID:C,GNU,Clang>:-fno-semantic-interposition>)
  target_include_directories(${target} PRIVATE ${root})
  target_include_directories(${target} INTERFACE
    "$<IF:$<BOOL:$<TARGET_PROPERTY:CMGLAB_LAYER>>,${root},${PROJECT_SOURCE_DIR}>")
  set_property(GLOBAL APPEND PROPERTY CMGLAB_LAYERS ${target})
endfunction()
