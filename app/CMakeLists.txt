# SPDX-License-Identifier: MIT
# cmglab executables. The CLI sub-commands live in app/cli/ (one file pair each); the GUI in
# app/gui/ (a library, present when CMGLAB_BUILD_GUI is on and app/gui exists), linked into its
# own executable cmglab-gui: `cmglab` links no Qt and execs cmglab-gui for `cmglab gui`
# (app/gui_launch.h), so that the headless commands start without loading Qt.
add_library(cmg_cli STATIC
  cli/run_command.cpp
  cli/params_command.cpp
  cli/runs_command.cpp
  cli/sweep_command.cpp
  cli/plan_command.cpp
)
target_include_directories(cmg_cli PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmg_cli PUBLIC cmg_sweep cmg_session cmg_rigs cmg_core CLI11::CLI11)
# `cmglab runs report`: the lab report (core/report, Qt-free).
target_link_libraries(cmg_cli PUBLIC cmg_report)
# Identification (`ident`) and AMBS linear-motor sizing (`ambs-size`) sub-commands.
target_sources(cmg_cli PRIVATE cli/ident_command.cpp)
target_link_libraries(cmg_cli PUBLIC cmg_ident)
if(TARGET cmg_picosat_ambs)
  target_sources(cmg_cli PRIVATE cli/ambs_size_command.cpp)
  target_link_libraries(cmg_cli PUBLIC cmg_picosat_ambs)
  target_compile_definitions(cmg_cli PUBLIC CMGLAB_HAVE_AMBS=1)
endif()

# gui/qt_arguments.cpp is plain C++: the front end splits Qt's options off as the GUI does.
add_executable(cmglab main.cpp gui_launch.cpp gui/qt_arguments.cpp)
target_link_libraries(cmglab PRIVATE cmg_cli cmg_build_info)  # cmg_build_info: --version
# Picosat envelope and steering-law sub-commands (app/cli/{envelope,steer}_command.*).
target_sources(cmglab PRIVATE cli/envelope_command.cpp cli/steer_command.cpp)
if(TARGET cmg_devices AND EXISTS ${PROJECT_SOURCE_DIR}/devices/register_devices.h)
  target_link_libraries(cmglab PRIVATE cmg_devices)
  target_compile_definitions(cmglab PRIVATE CMGLAB_HAVE_DEVICES)
  # `cmglab devices`: serial ports from sysfs (devices/transport/serial_ports.h).
  target_sources(cmglab PRIVATE cli/devices_command.cpp)
endif()
if(CMGLAB_BUILD_GUI AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gui/CMakeLists.txt)
  add_subdirectory(gui)
  add_executable(cmglab-gui gui_main.cpp gui_launch.cpp)
  target_include_directories(cmglab-gui PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(cmglab-gui PRIVATE cmg_gui cmg_build_info CLI11::CLI11)
  if(TARGET cmg_devices AND EXISTS ${PROJECT_SOURCE_DIR}/devices/register_devices.h)
    target_link_libraries(cmglab-gui PRIVATE cmg_devices)
    target_compile_definitions(cmglab-gui PRIVATE CMGLAB_HAVE_DEVICES)
  endif()
  set_target_properties(cmglab-gui PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
  # `cmglab gui` needs its sibling: building cmglab builds both.
  add_dependencies(cmglab cmglab-gui)
  target_compile_definitions(cmglab PRIVATE CMGLAB_HAVE_GUI)
endif()
# Put the binaries at the top of the build tree, so that `build/cmglab` works from the README
# (and cmglab finds cmglab-gui next to itself).
set_target_properties(cmglab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# cmglab-plot: renders the SVG of `cmglab sweep plot` into PNG with Qt Svg (offscreen), so that
# the cmglab executable itself links no Qt (core/sweep/sweep_plot.h). Needs only Qt Gui + Svg,
# so it is built without the GUI too when they are installed.
if(NOT TARGET Qt5::Svg)
  find_package(Qt5 5.15 QUIET COMPONENTS Gui Svg)
endif()
if(TARGET Qt5::Svg)
  add_executable(cmglab-plot plot/plot_main.cpp)
  target_link_libraries(cmglab-plot PRIVATE Qt5::Gui Qt5::Svg)
  set_target_properties(cmglab-plot PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
endif()
