# Recording format tests (CPU only).
saccade_add_test_suite(saccade_tests_record cpu RecordingTest.cpp)
target_link_libraries(saccade_tests_record PRIVATE saccade_record)
