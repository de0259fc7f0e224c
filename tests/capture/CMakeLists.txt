# X11 capture under a private Xvfb per test case (tests/x11/XvfbServer.h); label x11.
saccade_add_test_suite(saccade_tests_capture x11 X11CaptureTest.cpp)
target_include_directories(saccade_tests_capture PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(saccade_tests_capture PRIVATE saccade_capture X11::X11 X11::Xtst)

# A window to record in the CLI tests and by hand.
add_executable(saccade_test_window TestWindowMain.cpp)
target_include_directories(saccade_test_window PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(saccade_test_window PRIVATE X11::X11 X11::Xtst saccade_warnings)
set_target_properties(saccade_test_window PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
