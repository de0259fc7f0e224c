# games/: the reference games (deterministic simulation + software renderer + ground truth) and the
# windowed program `saccade-game`. Depends on app/core only.
add_library(saccade_game_rooftop STATIC
  rooftop/RooftopWorld.cpp
  rooftop/RooftopFx.cpp
  rooftop/RooftopRenderer.cpp
  rooftop/RooftopGame.cpp
  rooftop/RooftopBaselines.cpp)
target_include_directories(saccade_game_rooftop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saccade_game_rooftop PUBLIC saccade_core PRIVATE saccade_warnings)

# The evaluator core (loop, summary, JSON, CLI glue) shared by `saccade eval` and `saccade-game eval`.
add_library(saccade_games_eval STATIC Evaluate.cpp)
target_link_libraries(saccade_games_eval PUBLIC saccade_game_rooftop
  PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json Threads::Threads saccade_warnings)
target_link_libraries(saccade_games_eval INTERFACE CLI11::CLI11)

add_executable(saccade-game tools/SaccadeGameMain.cpp)
target_link_libraries(saccade-game PRIVATE saccade_games_eval saccade_game_rooftop CLI11::CLI11
  saccade_warnings)
find_package(X11 REQUIRED)
target_sources(saccade-game PRIVATE tools/X11Play.cpp)
target_include_directories(saccade-game PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(saccade-game PRIVATE X11::X11)
