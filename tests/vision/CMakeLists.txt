# Vision CPU suite: AIM basis files, FastICA, the AIM CPU reference's known answers. Label: cpu.
saccade_add_test_suite(saccade_tests_vision cpu AimCpuTest.cpp)
target_link_libraries(saccade_tests_vision PRIVATE saccade_vision)
