# SPDX-License-Identifier: MIT
# The planning preview (issue 15 §3) in the real main window under xvfb-run: the ECP loop plan
# before Start and planned vs achieved after the run, the gyrobike stabilisable region following
# live edits, the picosat planned momentum path. One ctest per test function.
if(NOT TARGET cmg_gui OR NOT TARGET cmg_devices)
  return()
endif()
find_program(CMGLAB_PLAN_XVFB xvfb-run)
add_executable(gui_plan_test plan_gui_test.cpp)
set_target_properties(gui_plan_test PROPERTIES AUTOMOC ON)
target_link_libraries(gui_plan_test PRIVATE cmg_gui cmg_session cmg_devices Qt5::Test)
target_include_directories(gui_plan_test PRIVATE ${PROJECT_SOURCE_DIR}
                                                 ${PROJECT_SOURCE_DIR}/tests/gui/lifecycle)
foreach(func ecpMultiLoopPlanAppearsBeforeStartAndTheRunFillsPlannedVsAchieved
             ecpIdealModelPickedInThePlanPanelReplansWithoutFriction
             gyrobikeRegionOnThePhasePortraitFollowsALiveWheelSpeedAndGainEdit
             picosatPlannedMomentumPathIsDrawnInTheEnvelopeTabBeforeTheSlew)
  string(SUBSTRING ${func} 0 1 first)
  string(TOUPPER ${first} first)
  string(SUBSTRING ${func} 1 -1 rest)
  set(name "gui_plan.${first}${rest}")
  set(cmd $<TARGET_FILE:gui_plan_test> ${func})
  if(CMGLAB_PLAN_XVFB)
    set(cmd ${CMGLAB_PLAN_XVFB} -a -s "-screen 0 1920x1200x24" ${cmd})
  endif()
  add_test(NAME "${name}" COMMAND ${cmd})
  set_tests_properties("${name}" PROPERTIES LABELS gui TIMEOUT 600
    ENVIRONMENT "CMGLAB_SCREENSHOT_DIR=${CMAKE_CURRENT_BINARY_DIR}/screenshots;QT_QPA_PLATFORM=xcb;CMGLAB_RESOURCES=${PROJECT_SOURCE_DIR}/resources")
endforeach()
