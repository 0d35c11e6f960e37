# SPDX-License-Identifier: MIT
if(NOT TARGET cmg_rig_gyrobike)
  return()
endif()
cmglab_add_gtest(gyrobike_model_test SOURCES gyrobike_model_test.cpp LIBS cmg_rig_gyrobike)
cmglab_add_gtest(gyrobike_lqr_test SOURCES gyrobike_lqr_test.cpp LIBS cmg_rig_gyrobike)
cmglab_add_gtest(gyrobike_closed_loop_test SOURCES gyrobike_closed_loop_test.cpp
                 LIBS cmg_rig_gyrobike)
cmglab_add_gtest(gyrobike_rig_test SOURCES gyrobike_rig_test.cpp LIBS cmg_rig_gyrobike)
# The shipped presets, run through the headless runner behind `cmglab run` (needs the rig
# catalog and the runtime).
if(TARGET cmg_rigs)
  cmglab_add_gtest(gyrobike_presets_test SOURCES gyrobike_presets_test.cpp LIBS cmg_session)
endif()
# Robustness with the hardware imperfections (issue 14 items 1-2): harness and headless runner.
if(TARGET cmg_rigs)
  cmglab_add_gtest(gyrobike_robustness_test SOURCES gyrobike_robustness_test.cpp LIBS cmg_session)
endif()
# The stabilisable region of the planning preview (issue 15 §3) against the full simulation.
if(TARGET cmg_rigs)
  cmglab_add_gtest(gyrobike_plan_test SOURCES plan_test.cpp LIBS cmg_session TIMEOUT 600)
endif()
