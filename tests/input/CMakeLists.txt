# XTest key sink safety tests under a private Xvfb per test case; label x11.
add_executable(saccade_test_keyhold KeyHoldChild.cpp)
target_link_libraries(saccade_test_keyhold PRIVATE saccade_input saccade_warnings)
set_target_properties(saccade_test_keyhold PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

saccade_add_test_suite(saccade_tests_input x11 KeySinkTest.cpp)
target_include_directories(saccade_tests_input PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(saccade_tests_input PRIVATE saccade_input X11::X11 X11::Xtst)
target_compile_definitions(saccade_tests_input PRIVATE SACCADE_KEYHOLD_CHILD="$<TARGET_FILE:saccade_test_keyhold>")
add_dependencies(saccade_tests_input saccade_test_keyhold)

# Which keys the X server has down (XQueryKeymap), for the live CLI tests.
add_executable(saccade_test_keystate KeyStateMain.cpp)
target_link_libraries(saccade_test_keystate PRIVATE X11::X11 saccade_warnings)
set_target_properties(saccade_test_keystate PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
