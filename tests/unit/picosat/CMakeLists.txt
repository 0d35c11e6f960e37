# SPDX-License-Identifier: MIT
# Picosat rig (RIGS.md Rig 3): geometry, steering laws, envelope, dynamics, closed loop.
cmglab_add_gtest(picosat_model_test
  SOURCES geometry_test.cpp steering_test.cpp envelope_test.cpp sda_continuity_test.cpp
  LIBS cmg_rig_picosat)
cmglab_add_gtest(picosat_dynamics_test
  SOURCES dynamics_test.cpp ambs_plant_test.cpp ambs_inertia_test.cpp
  LIBS cmg_rig_picosat)
cmglab_add_gtest(picosat_closed_loop_test
  SOURCES closed_loop_test.cpp
  LIBS cmg_rig_picosat)
# The shipped presets through the lead's headless runner (the same path as `cmglab run`).
if(TARGET cmg_rigs)
  cmglab_add_gtest(picosat_presets_test
    SOURCES presets_test.cpp
    LIBS cmg_session)
endif()
# The control session's first tick (issue 14 item 4), with the picosat rig and its twin.
if(TARGET cmg_rigs)
  cmglab_add_gtest(picosat_first_tick_test
    SOURCES first_tick_test.cpp
    LIBS cmg_core cmg_rigs)
endif()
# The planning preview's momentum path (issue 15 §3) against the headless run and sing_dist.
if(TARGET cmg_rigs)
  cmglab_add_gtest(picosat_plan_test SOURCES plan_test.cpp LIBS cmg_session TIMEOUT 600)
endif()
