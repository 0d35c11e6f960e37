# SPDX-License-Identifier: MIT
# cmg_gui: the main window and the bridge between the control thread and Qt (RunController).
# app/main.cpp calls cmg::app::runGui() (run_gui.h).
add_library(cmg_gui STATIC
  event_text.cpp
  run_controller.cpp
  run_frame.cpp
  run_recording.cpp
  run_connect.cpp
  run_guard.cpp
  connect_progress.cpp
  window_layout.cpp
  help_dialogs.cpp
  rig_views.cpp
  plan_preview.cpp
  region_view.cpp
  path_preview.cpp
  plot_presets.cpp
  envelope_feeder.cpp
  ident_target.cpp
  ident_controller.cpp
  run_library.cpp
  status_panel.cpp
  main_window.cpp
  main_window_menus.cpp
  run_gui.cpp
  serial_port_choices.cpp
  qt_arguments.cpp
  session_settings.cpp
  cmglab_gui.qrc
)
set_target_properties(cmg_gui PROPERTIES AUTOMOC ON AUTORCC ON)  # AUTORCC: the window icon
# Help -> About names the build type.
target_compile_definitions(cmg_gui PRIVATE CMGLAB_BUILD_TYPE="${CMAKE_BUILD_TYPE}")
target_include_directories(cmg_gui PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(cmg_gui PUBLIC cmg_widgets cmg_rigs cmg_core Qt5::Widgets)
# The device dialog's port list (devices/transport/serial_ports.h).
target_link_libraries(cmg_gui PRIVATE cmg_devices)
# The planning previews' dry runs (core/session/dry_run.h, ecp_loop_plan.h, momentum_path_plan.h).
target_link_libraries(cmg_gui PUBLIC cmg_session)
# The Runs panel's "Report…" (core/report, Qt-free).
target_link_libraries(cmg_gui PUBLIC cmg_report)
