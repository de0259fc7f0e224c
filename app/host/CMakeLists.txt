# app/host: the `saccade` program (CLI subcommands, frame loop, evaluator). Links everything.
add_executable(saccade main.cpp GpuInfoCommand.cpp FoveateCommand.cpp DemoCommand.cpp
  RecordCommand.cpp ExportCommand.cpp CaptureBenchCommand.cpp)
target_link_libraries(saccade PRIVATE saccade_core saccade_gpu saccade_vision saccade_capture saccade_input
  saccade_record CLI11::CLI11
  nlohmann_json::nlohmann_json saccade_warnings)
