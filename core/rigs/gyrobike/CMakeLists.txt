# SPDX-License-Identifier: MIT
# cmg_rig_gyrobike: the gyro-stabilised two-wheeled vehicle (RIGS.md "Rig 2").
add_library(cmg_rig_gyrobike STATIC
  gyrobike_params.cpp
  gyrobike_model.cpp
  gyrobike_lqr.cpp
  gyrobike_controller.cpp
  gyrobike_sim_device.cpp
  gyrobike_rig.cpp
  stabilisable_region.cpp
)
cmglab_layer(cmg_rig_gyrobike PATHS core/rigs/gyrobike)
target_link_libraries(cmg_rig_gyrobike PUBLIC cmg_rig)
