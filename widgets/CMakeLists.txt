# SPDX-License-Identifier: MIT
# cmg_widgets: the Qt/Qwt/DataVisualization widgets of cmglab. Uses core *types* only (signal
# layout, parameter registry); never devices/, never the runtime (app/gui bridges to it).
add_library(cmg_widgets STATIC
  telemetry_buffer.cpp
  decimated_series.cpp
  xy_series.cpp
  plot_style.cpp
  signal_list.cpp
  strip_chart.cpp
  xy_plot.cpp
  plot_tabs.cpp
  parameter_edit_command.cpp
  parameter_diff_dialog.cpp
  parameter_panel.cpp
  event_log.cpp
  stop_panel.cpp
  device_dialog.cpp
  sequence_panel.cpp
  opengl_probe.cpp
  envelope_view.cpp
  envelope_panel.cpp
  runs_panel.cpp
  plan_table.cpp
  ident_panel.cpp
)
set_target_properties(cmg_widgets PROPERTIES AUTOMOC ON)
target_include_directories(cmg_widgets PUBLIC ${PROJECT_SOURCE_DIR})
# Core headers use `signals` as a name: Qt keywords off, Q_SIGNALS / Q_EMIT instead.
target_compile_definitions(cmg_widgets PUBLIC QT_NO_KEYWORDS)
# The "Identify & tune" panel shows core/ident's report (types and pure functions).
target_link_libraries(cmg_widgets PUBLIC cmg_ident)
target_link_libraries(cmg_widgets PUBLIC cmg_core Qt5::Widgets Qt5::Svg Qt5::DataVisualization
                                         PkgConfig::QWT)
