# SPDX-License-Identifier: MIT
cmglab_add_gtest(ident_fit_test
  SOURCES broida_test.cpp fopdt_fit_test.cpp chr_tuning_test.cpp step_metrics_test.cpp
          integrating_fit_test.cpp step_csv_test.cpp step_test_report_test.cpp
  LIBS cmg_ident)

# The CLI sub-commands (app/cli/ident_command, ambs_size_command) exercised without main.
if(NOT TARGET cmg_picosat_ambs AND EXISTS ${PROJECT_SOURCE_DIR}/core/rigs/picosat/ambs/CMakeLists.txt)
  add_subdirectory(${PROJECT_SOURCE_DIR}/core/rigs/picosat/ambs
                   ${CMAKE_BINARY_DIR}/standalone/picosat_ambs_for_cli)
endif()
if(TARGET cmg_picosat_ambs)
  cmglab_add_gtest(ident_cli_test
    SOURCES ident_cli_test.cpp ${PROJECT_SOURCE_DIR}/app/cli/ident_command.cpp
            ${PROJECT_SOURCE_DIR}/app/cli/ambs_size_command.cpp
    LIBS cmg_ident cmg_picosat_ambs CLI11::CLI11)
endif()
