# agent/sdk: C++ helpers for plugin authors (speed estimation, jump planning, RANSAC parabola, screen
# detection, tWM/vWM, the C++ plugin wrapper, the perception log). Static and position-independent
# because it links into MODULE plugins. Depends on std, Eigen, toml++, agent.h and the header-only
# core types (core/Result.h, core/Rng.h) through the include path: it does not link saccade_core
# (not built position-independent; a plugin logs through saccade_host::log instead).
add_library(saccade_agent_sdk STATIC
  SpeedEstimator.cpp
  RansacParabola.cpp
  JumpPhysics.cpp
  JumpPlanner.cpp
  ScreenDetector.cpp
  NotePad.cpp
  PerceptionLog.cpp
  JumpFit.cpp)
set_target_properties(saccade_agent_sdk PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(saccade_agent_sdk PUBLIC
  ${PROJECT_SOURCE_DIR}/agent/include ${PROJECT_SOURCE_DIR}/agent ${PROJECT_SOURCE_DIR}/app)
target_link_libraries(saccade_agent_sdk PUBLIC Eigen3::Eigen PRIVATE PkgConfig::TOMLPP saccade_warnings)
