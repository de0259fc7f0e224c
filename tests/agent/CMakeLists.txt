# tests/agent: the agent SDK (CPU algorithms, some against the headless rooftop game, which only
# tests may use), the plugin loader with tiny test plugins, and fit-jumps.
saccade_add_test_suite(saccade_tests_agent cpu
  SpeedEstimatorTest.cpp RansacParabolaTest.cpp MemoryTest.cpp ScreenDetectorTest.cpp JumpPlannerTest.cpp)
target_link_libraries(saccade_tests_agent PRIVATE saccade_agent_sdk saccade_game_rooftop)
