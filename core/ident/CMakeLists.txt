# SPDX-License-Identifier: MIT
# cmg_ident: step-response identification and tuning (Broida, least-squares FOPDT, CHR, SIMC for
# integrating position plants; the whole report of a step test the CLI and the GUI show).
# Pure C++17 + Eigen; no Qt, no Asio.
add_library(cmg_ident STATIC
  step_data.cpp
  step_metrics.cpp
  fopdt_model.cpp
  fopdt_fit.cpp
  chr_tuning.cpp
  integrating_fit.cpp
  step_test_report.cpp
)
cmglab_layer(cmg_ident PATHS core/ident)
target_link_libraries(cmg_ident PUBLIC cmg_common)
