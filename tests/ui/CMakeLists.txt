# tests/ui: the debugger. Session (no window, cpu backend): label cpu. The end-to-end tests run the
# real `saccade` under Xvfb (tests/cli/xvfb.sh inside the test; the live-window case
# also `saccade-game`): label x11.
saccade_add_test_suite(saccade_tests_session cpu SessionTest.cpp PerceptBuilderTest.cpp)
target_link_libraries(saccade_tests_session PRIVATE saccade_session saccade_game_rooftop)
add_dependencies(saccade_tests_session saccade_agent_rooftop)

saccade_add_test_suite(saccade_tests_ui x11 ScreenshotTest.cpp)
target_link_libraries(saccade_tests_ui PRIVATE saccade_vision saccade_record saccade_game_rooftop nlohmann_json::nlohmann_json)
add_dependencies(saccade_tests_ui saccade saccade-game saccade_agent_rooftop)
