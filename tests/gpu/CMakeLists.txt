# GPU suite: every kernel against its CPU reference on the real Vulkan device (lavapipe in CI) with
# validation layers on; any validation message fails the test. Label: gpu.
saccade_add_test_suite(saccade_tests_gpu gpu GpuCoreTest.cpp EarlyVisionTest.cpp HoughTest.cpp SalientTest.cpp
  CnnStageTest.cpp AimTest.cpp PipelineTest.cpp)
target_link_libraries(saccade_tests_gpu PRIVATE saccade_vision saccade_gpu saccade_game_rooftop)
