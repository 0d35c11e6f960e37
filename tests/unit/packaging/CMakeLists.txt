# SPDX-License-Identifier: MIT
# Issue 18 item 5: where presets are looked for (XDG data directories beside the shipped ones).
# Issue 16: where the Python module (a library inside python3) finds the resources.
cmglab_add_gtest(packaging_unit_tests SOURCES preset_dirs_test.cpp library_resources_test.cpp
                 LIBS cmg_core)
