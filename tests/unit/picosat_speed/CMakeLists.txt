# SPDX-License-Identifier: MIT
# Issue 17's picosat speed-ups against what they replaced: the plant's block elimination of the
# [ω̇; δ̈] system against the general 7×7 LU, and the tracked nearest-singular-point search
# against the ring search, on states the presets do not reach (torque-driven gimbals, yaw bench);
# the set-up's streamed, shared singular-point index against the envelope it replaced; the
# steering law's Jacobi eigen-decomposition against Eigen's solver.
if(TARGET cmg_rig_picosat)
  cmglab_add_gtest(picosat_speed_test
    SOURCES plant_block_solve_test.cpp singular_point_tracker_test.cpp
      singular_index_setup_test.cpp steering_eigen_test.cpp device_rk4_test.cpp
    LIBS cmg_rig_picosat)
endif()
