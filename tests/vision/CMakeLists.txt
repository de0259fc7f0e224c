# Vision CPU suite: code that needs no Vulkan device (AIM basis files and FastICA, CNN weights,
# reference and trainer, salient-point thinning, mean-shift, the runner track, the shipped presets). Label: cpu.
saccade_add_test_suite(saccade_tests_vision cpu AimCpuTest.cpp CnnTest.cpp EarlyVisionCpuTest.cpp SalientSamplingTest.cpp MeanShiftTest.cpp RunnerTrackTest.cpp
  PresetsTest.cpp)
target_link_libraries(saccade_tests_vision PRIVATE saccade_vision)

# The HUD number reader against the reference game's own renderer (the truth of every frame). Label: cpu.
saccade_add_test_suite(saccade_tests_hud cpu HudReaderTest.cpp)
target_link_libraries(saccade_tests_hud PRIVATE saccade_vision saccade_game_rooftop)
