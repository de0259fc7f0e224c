# app/host: the `saccade` program (CLI subcommands, frame loop, evaluator). Links everything.
add_executable(saccade main.cpp GpuInfoCommand.cpp FoveateCommand.cpp DemoCommand.cpp EvalCommand.cpp
  CnnBenchCommand.cpp TrainCnnCommand.cpp LearnAimCommand.cpp AimBenchCommand.cpp AimCommand.cpp)
target_link_libraries(saccade PRIVATE saccade_core saccade_gpu saccade_vision saccade_games_eval CLI11::CLI11
  nlohmann_json::nlohmann_json saccade_warnings)
