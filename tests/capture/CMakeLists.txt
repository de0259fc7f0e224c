# X11 capture under a private Xvfb per test case (tests/x11/XvfbServer.h); label x11.
saccade_add_test_suite(saccade_tests_capture x11 X11CaptureTest.cpp)
target_include_directories(saccade_tests_capture PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(saccade_tests_capture PRIVATE saccade_capture X11::X11 X11::Xtst)
