# SPDX-License-Identifier: MIT
# Issue 18 items 2-3: the Debian package built by CPack, extracted into a scratch root and run
# from there (label "packaging"; it packs the built binaries, so it runs after the build).
# lupdate finds every tr() of the GUI in the context the program asks in (item 5).
find_program(CMGLAB_LUPDATE lupdate HINTS /usr/lib/qt5/bin)
if(CMGLAB_LUPDATE AND EXISTS /usr/lib/qt5/bin/lupdate)
  add_test(NAME translations_lupdate_extracts_every_gui_text_without_warnings
    COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/update-translations.sh --check)
  set_tests_properties(translations_lupdate_extracts_every_gui_text_without_warnings PROPERTIES
    LABELS unit TIMEOUT 120)
endif()

find_program(CMGLAB_DPKG_DEB dpkg-deb)
if(NOT CMGLAB_DPKG_DEB OR NOT TARGET cmglab)
  return()
endif()
set(gui OFF)
if(CMGLAB_BUILD_GUI AND TARGET cmg_gui)
  set(gui ON)
endif()
# The Python module (python/): the package must ship it, and it must import from the root.
set(python OFF)
if(TARGET cmglab_python)
  set(python ON)
endif()
add_test(NAME packaging_deb_installs_into_a_scratch_root_and_runs_an_installed_preset
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deb_package_test.sh ${CMAKE_BINARY_DIR}
          ${PROJECT_VERSION} ${gui} ${python})
set_tests_properties(packaging_deb_installs_into_a_scratch_root_and_runs_an_installed_preset
  PROPERTIES LABELS packaging TIMEOUT 900 RUN_SERIAL ON)
