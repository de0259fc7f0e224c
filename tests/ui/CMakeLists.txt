# tests/ui: the debugger. Session (no window, cpu backend): label cpu. The screenshot end-to-end
# test runs the real `saccade` under Xvfb (xvfb-run inside the test): label x11.
saccade_add_test_suite(saccade_tests_session cpu SessionTest.cpp)
target_link_libraries(saccade_tests_session PRIVATE saccade_session saccade_game_rooftop)
add_dependencies(saccade_tests_session saccade_agent_rooftop)

saccade_add_test_suite(saccade_tests_ui x11 ScreenshotTest.cpp)
target_link_libraries(saccade_tests_ui PRIVATE saccade_vision nlohmann_json::nlohmann_json)
add_dependencies(saccade_tests_ui saccade saccade_agent_rooftop)
