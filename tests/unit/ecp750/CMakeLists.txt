# SPDX-License-Identifier: MIT
if(NOT TARGET cmg_rig_ecp750)
  return()
endif()
cmglab_add_gtest(ecp750_model_test SOURCES ecp750_model_test.cpp LIBS cmg_rig_ecp750)
cmglab_add_gtest(ecp750_bang_bang_test SOURCES ecp750_bang_bang_test.cpp LIBS cmg_rig_ecp750)
cmglab_add_gtest(ecp750_rig_test SOURCES ecp750_rig_test.cpp LIBS cmg_rig_ecp750)
cmglab_add_gtest(ecp750_maneuver_test SOURCES ecp750_maneuver_test.cpp LIBS cmg_rig_ecp750
                 TIMEOUT 600)
# The shipped presets through the headless runner behind `cmglab run` (needs the rig catalog
# and the runtime).
if(TARGET cmg_rigs)
  cmglab_add_gtest(ecp750_presets_test SOURCES ecp750_presets_test.cpp LIBS cmg_session TIMEOUT 600)
endif()
# Robustness to encoder quantisation and to control rates (issue 14 items 3 and 7).
if(TARGET cmg_rigs)
  cmglab_add_gtest(ecp750_robustness_test SOURCES ecp750_robustness_test.cpp LIBS cmg_session)
endif()
# The planning preview (issue 15 §3): dry runs of the presets against the formula and the twin.
if(TARGET cmg_rigs)
  cmglab_add_gtest(ecp750_plan_test SOURCES plan_test.cpp LIBS cmg_session TIMEOUT 600)
endif()
# `cmglab plan`, the real binary (exit status, JSON against the in-process plan).
if(TARGET cmg_rigs AND TARGET cmglab)
  cmglab_add_gtest(plan_cli_test SOURCES plan_cli_test.cpp LIBS cmg_session TIMEOUT 300)
  add_dependencies(plan_cli_test cmglab)
  target_compile_definitions(plan_cli_test PRIVATE CMGLAB_BIN="$<TARGET_FILE:cmglab>")
endif()
