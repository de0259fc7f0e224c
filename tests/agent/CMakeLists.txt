# tests/agent: the agent SDK (CPU algorithms, some against the headless rooftop game, which only
# tests may use), the plugin loader with tiny test plugins, and fit-jumps.
saccade_add_test_suite(saccade_tests_agent cpu
  SpeedEstimatorTest.cpp RansacParabolaTest.cpp MemoryTest.cpp ScreenDetectorTest.cpp JumpPlannerTest.cpp
  JumpFitTest.cpp AgentWrapperTest.cpp SpeedInGameTest.cpp ScanLineTest.cpp)
target_link_libraries(saccade_tests_agent PRIVATE saccade_agent_sdk saccade_game_rooftop)

# Tiny test plugins (MODULE libraries, built only for tests) and the loader tests.
set(TEST_PLUGIN_DIR ${PROJECT_BINARY_DIR}/tests/plugins)
function(saccade_test_plugin target)
  add_library(${target} MODULE ${ARGN})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/agent/include)
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TEST_PLUGIN_DIR} C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden)
  if(ARGN MATCHES "\\.c(;|$)")  # C plugins: saccade_warnings carries C++-only flags
    target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic $<$<BOOL:${SACCADE_WERROR}>:-Werror>)
  else()
    target_link_libraries(${target} PRIVATE saccade_warnings)
  endif()
endfunction()
foreach(v 1 2)
  saccade_test_plugin(saccade_test_plugin_good_v${v} plugins/GoodPlugin.cpp)
  target_link_libraries(saccade_test_plugin_good_v${v} PRIVATE saccade_agent_sdk)
  target_compile_definitions(saccade_test_plugin_good_v${v} PRIVATE TEST_PLUGIN_VERSION=${v})
  target_compile_options(saccade_test_plugin_good_v${v} PRIVATE -fno-gnu-unique)
endforeach()
saccade_test_plugin(saccade_test_plugin_abi999 plugins/AbiMismatchPlugin.c)
saccade_test_plugin(saccade_test_plugin_noentry plugins/NoEntryPlugin.c)
saccade_test_plugin(saccade_test_plugin_smalltable plugins/SmallTablePlugin.c)

saccade_add_test_suite(saccade_tests_agent_host cpu AgentPluginTest.cpp)
target_link_libraries(saccade_tests_agent_host PRIVATE saccade_agent_host saccade_agent_sdk)
add_dependencies(saccade_tests_agent_host saccade_test_plugin_good_v1 saccade_test_plugin_good_v2
  saccade_test_plugin_abi999 saccade_test_plugin_noentry saccade_test_plugin_smalltable)
target_compile_definitions(saccade_tests_agent_host PRIVATE
  PLUGIN_GOOD_V1="$<TARGET_FILE:saccade_test_plugin_good_v1>"
  PLUGIN_GOOD_V2="$<TARGET_FILE:saccade_test_plugin_good_v2>"
  PLUGIN_ABI999="$<TARGET_FILE:saccade_test_plugin_abi999>"
  PLUGIN_NOENTRY="$<TARGET_FILE:saccade_test_plugin_noentry>"
  PLUGIN_SMALLTABLE="$<TARGET_FILE:saccade_test_plugin_smalltable>"
  TEST_PLUGIN_DIR="${TEST_PLUGIN_DIR}")

# The perception-log fixture for the fit-jumps CLI tests (tests/cli).
add_executable(saccade_make_jump_log MakeJumpLog.cpp)
target_link_libraries(saccade_make_jump_log PRIVATE saccade_agent_sdk saccade_game_rooftop saccade_warnings)
set_target_properties(saccade_make_jump_log PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tests)

# The agent sees pixels only: nothing under agent/ may include a reference-game header.
add_test(NAME cpu/agent_includes_no_game_headers
  COMMAND sh -c "! grep -rnE '#include [<\"](rooftop|unicorn|Game\\.h|games/)' ${PROJECT_SOURCE_DIR}/agent")
set_tests_properties(cpu/agent_includes_no_game_headers PROPERTIES LABELS cpu)
