# tests/games: the reference game rooftop (physics, generator, determinism, death causes), the CNN's
# labelling rule from its ground truth (host/PatchLabels.cpp, compiled in: the host has no library
# for it) and, under Xvfb, the live window.
saccade_add_test_suite(saccade_tests_games cpu RooftopTest.cpp PatchLabelsTest.cpp ${PROJECT_SOURCE_DIR}/app/host/PatchLabels.cpp)
target_link_libraries(saccade_tests_games PRIVATE saccade_game_rooftop)
target_include_directories(saccade_tests_games PRIVATE ${PROJECT_SOURCE_DIR}/app)

find_program(XVFB Xvfb)
find_program(XDOTOOL xdotool)
if(XVFB AND XDOTOOL)
  # tests/cli/xvfb.sh rather than `xvfb-run -a`, whose display pick races under ctest -j.
  add_test(NAME x11/rooftop_window
    COMMAND env XVFB_SCREEN=1280x720x24 ${PROJECT_SOURCE_DIR}/tests/cli/xvfb.sh
            ${CMAKE_CURRENT_SOURCE_DIR}/x11_rooftop_test.sh $<TARGET_FILE:saccade-game>)
  set_tests_properties(x11/rooftop_window PROPERTIES LABELS x11 TIMEOUT 60)
endif()
