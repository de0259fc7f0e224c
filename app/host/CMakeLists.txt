# app/host: the `saccade` program (CLI subcommands, frame loop, evaluator). Links everything.
# saccade_agent_host: the plugin loader, a library of its own so tests can load test plugins.
add_library(saccade_agent_host STATIC AgentPlugin.cpp)
target_include_directories(saccade_agent_host PUBLIC ${PROJECT_SOURCE_DIR}/app ${PROJECT_SOURCE_DIR}/agent/include)
target_link_libraries(saccade_agent_host PUBLIC saccade_core ${CMAKE_DL_LIBS} PRIVATE saccade_warnings)

# saccade_session: the headless player and the debugger's live frame loop (no UI; its sources: the
# built-in game, .srec recordings, a live X11 window with XTest keys), shared by the program, the UI
# library and the tests.
add_library(saccade_session STATIC PerceptBuilder.cpp HeadlessAgent.cpp Session.cpp Presets.cpp)
target_link_libraries(saccade_session PUBLIC saccade_core saccade_gpu saccade_vision saccade_games_eval
  saccade_agent_host saccade_record saccade_capture saccade_input nlohmann_json::nlohmann_json PRIVATE saccade_warnings)

# saccade_live: the live loop on an X11 window (capture -> pipeline -> plugin -> XTest keys, recording).
add_library(saccade_live STATIC LiveRunner.cpp)
target_link_libraries(saccade_live PUBLIC saccade_session saccade_capture saccade_input saccade_record
  PRIVATE saccade_warnings)

add_subdirectory(${PROJECT_SOURCE_DIR}/ui ${PROJECT_BINARY_DIR}/ui)

add_executable(saccade main.cpp GpuInfoCommand.cpp FoveateCommand.cpp DemoCommand.cpp EvalCommand.cpp EvalMergeCommand.cpp EvalReport.cpp
  CnnBenchCommand.cpp TrainCnnCommand.cpp BenchCommand.cpp FitJumpsCommand.cpp
  CollectPatchesCommand.cpp PatchLabels.cpp AccuracyCommand.cpp AgentInfoCommand.cpp LearnAimCommand.cpp AimBenchCommand.cpp
  AimCommand.cpp RecordCommand.cpp ExportCommand.cpp CaptureBenchCommand.cpp DebuggerCommand.cpp
  DumpFramesCommand.cpp LiveCommand.cpp LearnHudCommand.cpp)
target_link_libraries(saccade PRIVATE saccade_core saccade_gpu saccade_vision saccade_games_eval saccade_agent_host
  saccade_agent_sdk saccade_session saccade_live saccade_ui saccade_capture saccade_input saccade_record CLI11::CLI11
  nlohmann_json::nlohmann_json saccade_warnings)
