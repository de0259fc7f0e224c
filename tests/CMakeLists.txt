# tests/: doctest suites registered with CTest, one executable per area. Labels: cpu (fast loop,
# `ctest -L cpu`), gpu (Vulkan on lavapipe with validation layers), x11 (under Xvfb), cli.
include(doctest)

add_library(saccade_doctest_main STATIC doctest_main.cpp)
target_link_libraries(saccade_doctest_main PUBLIC doctest::doctest)

# saccade_add_test_suite(NAME LABEL src...): one executable, each TEST_CASE its own CTest test.
function(saccade_add_test_suite name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE saccade_doctest_main saccade_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests)  # "TestFrames.h"
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)
  target_compile_definitions(${name} PRIVATE
    SACCADE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" SACCADE_BINARY_DIR="${PROJECT_BINARY_DIR}")
  doctest_discover_tests(${name} TEST_PREFIX "${label}/" PROPERTIES LABELS ${label}
    WORKING_DIRECTORY ${PROJECT_BINARY_DIR})
endfunction()

saccade_add_test_suite(saccade_tests_core cpu core/ParamsTest.cpp core/RngTest.cpp)
target_link_libraries(saccade_tests_core PRIVATE saccade_core)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/games/CMakeLists.txt)
  add_subdirectory(games)
endif()

if(NOT SACCADE_GAMES_ONLY)
  add_subdirectory(vision)
  add_subdirectory(gpu)
  add_subdirectory(record)
  add_subdirectory(capture)
  add_subdirectory(input)
  add_subdirectory(cli)
endif()

if(NOT SACCADE_GAMES_ONLY)
  add_subdirectory(agent)
endif()

if(NOT SACCADE_GAMES_ONLY)
  add_subdirectory(ui)
endif()
