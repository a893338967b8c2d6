# QtTest GUI tests of formfind-gui, run under a virtual X display (Qt's offscreen platform has no
# OpenGL): one CTest test per test function, plus the scripted command line; and the shell view's
# scene builder, which needs neither.
find_package(Qt6 QUIET COMPONENTS Test)
find_program(XVFB_RUN xvfb-run)
if(TARGET ffgui AND Qt6Test_FOUND)
  set(CMAKE_AUTOMOC ON)
  add_executable(gui_tests gui_test.cpp)
  target_link_libraries(gui_tests PRIVATE ffgui Qt6::Test)
  target_compile_definitions(gui_tests PRIVATE FF_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               FF_FORMFIND="$<TARGET_FILE:formfind>")
  add_dependencies(gui_tests formfind formfind-gui)
  ff_warnings(gui_tests)
  if(XVFB_RUN)
    set(_display ${XVFB_RUN} -a -s "-screen 0 1600x1000x24")
  else()
    message(STATUS "xvfb-run not found: GUI tests run on the current display")
    set(_display)
  endif()
  foreach(t openRunMatchesCli toggleSupportAndUndo paintLoadsAndUndo pointLoadAndUndo parametersUndo
            exportStepThroughMenu shellViewNotBlank failureShowsMessage saveAndReopen packingShowsSpheres
            cancelAndResponsiveness newProjectsAndRecent exportEveryFormat packingMatchesCli blocksViewAndExport
            cornersOnlyAndSagMatchCli toggleFreeEdgeSupportAndSag forceDiagramClosesFreeEdges
            sagRebuildOffGuiThread loadTargetAndUndo fitDomeMatchesCli liveDragH liveBrushStroke liveRiseSettles
            liveFailureKeepsLastShell liveAfterPlanChangeStartsCold)
    add_test(NAME gui.${t} COMMAND ${_display} $<TARGET_FILE:gui_tests> ${t})
    set_tests_properties(gui.${t} PROPERTIES TIMEOUT 600 ENVIRONMENT "QT_QPA_PLATFORM=xcb")
  endforeach()
  # buildShellScene needs no OpenGL and no display.
  add_executable(shell_scene_tests shell_scene_test.cpp)
  target_link_libraries(shell_scene_tests PRIVATE ffgui Qt6::Test)
  ff_warnings(shell_scene_tests)
  add_test(NAME gui.shell_scene COMMAND $<TARGET_FILE:shell_scene_tests>)
  set_tests_properties(gui.shell_scene PROPERTIES TIMEOUT 120 ENVIRONMENT "QT_QPA_PLATFORM=offscreen")
  add_test(NAME gui.script_screenshot
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/script_test.sh $<TARGET_FILE:formfind-gui> ${CMAKE_SOURCE_DIR} ${XVFB_RUN})
  set_tests_properties(gui.script_screenshot PROPERTIES TIMEOUT 600)
endif()
