# SPDX-License-Identifier: MIT
# The "Identify & tune" panel in the real main window under xvfb-run, driven by clicks on the
# simulated picosat rig: step test -> fit -> apply -> closed-loop position step, compared with
# the real `cmglab` binary (runs export + ident) on the run the GUI recorded; refusals; rigs
# without a step test. One ctest per test function.
if(NOT TARGET cmg_gui OR NOT TARGET cmglab)
  return()
endif()
find_program(CMGLAB_IDENT_XVFB xvfb-run)
add_executable(gui_ident_test ident_gui_test.cpp)
set_target_properties(gui_ident_test PROPERTIES AUTOMOC ON)
target_link_libraries(gui_ident_test PRIVATE cmg_gui cmg_ident Qt5::Test)
if(TARGET cmg_devices)
  target_link_libraries(gui_ident_test PRIVATE cmg_devices)
endif()
target_include_directories(gui_ident_test PRIVATE ${PROJECT_SOURCE_DIR}
                                                  ${PROJECT_SOURCE_DIR}/tests/gui/lifecycle)
add_dependencies(gui_ident_test cmglab)
foreach(func stepTestFitApplyAndPositionStepMatchTheCli
             dataThatCannotBeFittedIsRefusedAndApplyWaitsForThePanelsRun
             rigsWithoutAStepTestHaveNoIdentifyTab)
  string(SUBSTRING ${func} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${func} 1 -1 rest)
  set(name "gui_ident.${first}${rest}")
  set(cmd $<TARGET_FILE:gui_ident_test> ${func})
  if(CMGLAB_IDENT_XVFB)
    set(cmd ${CMGLAB_IDENT_XVFB} -a -s "-screen 0 1920x1200x24" ${cmd})
  endif()
  add_test(NAME "${name}" COMMAND ${cmd})
  set_tests_properties("${name}" PROPERTIES LABELS gui TIMEOUT 300
    ENVIRONMENT "CMGLAB_SCREENSHOT_DIR=${CMAKE_CURRENT_BINARY_DIR}/screenshots;QT_QPA_PLATFORM=xcb;CMGLAB_RESOURCES=${PROJECT_SOURCE_DIR}/resources;CMGLAB_BIN=$<TARGET_FILE:cmglab>")
endforeach()
