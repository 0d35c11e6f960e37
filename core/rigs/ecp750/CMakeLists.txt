# SPDX-License-Identifier: MIT
# ECP Model 750 CMG rig: plant model, simulated twin, computed torque, bang-bang and
# geometric-phase controllers, the Rig implementation.
add_library(cmg_rig_ecp750 STATIC
  bang_bang_law.cpp
  computed_torque.cpp
  ecp750_model.cpp
  ecp750_rig.cpp
  ecp750_sim_device.cpp
  geometric_phase_controller.cpp
  loop_plan.cpp
)
cmglab_layer(cmg_rig_ecp750 PATHS core/rigs/ecp750)
target_link_libraries(cmg_rig_ecp750 PUBLIC cmg_rig)
