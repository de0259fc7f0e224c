# tests/games: the reference game rooftop (physics, generator, determinism, death causes) and, under
# Xvfb, the live window.
saccade_add_test_suite(saccade_tests_games cpu RooftopTest.cpp)
target_link_libraries(saccade_tests_games PRIVATE saccade_game_rooftop)

find_program(XVFB_RUN xvfb-run)
find_program(XDOTOOL xdotool)
if(XVFB_RUN AND XDOTOOL)
  add_test(NAME x11/rooftop_window
    COMMAND ${XVFB_RUN} -a -s "-screen 0 1280x720x24"
            ${CMAKE_CURRENT_SOURCE_DIR}/x11_rooftop_test.sh $<TARGET_FILE:saccade-game>)
  set_tests_properties(x11/rooftop_window PROPERTIES LABELS x11 TIMEOUT 60)
endif()
