# SPDX-License-Identifier: MIT
# cmg_session: the layer that composes a rig (the catalog), the runtime and the recorder into a
# run — the headless runner behind `cmglab run`, and the dry runs of the planning previews
# (dry_run.h, ecp_loop_plan.h, momentum_path_plan.h). Nothing in core/ below it includes it.
add_library(cmg_session STATIC headless_run.cpp dry_run.cpp ecp_loop_plan.cpp
                        momentum_path_plan.cpp)
cmglab_layer(cmg_session PATHS core/session)
target_link_libraries(cmg_session PUBLIC cmg_recorder cmg_rigs)
