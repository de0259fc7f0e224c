# agent/sdk: C++ helpers for plugin authors (speed estimation, jump planning, RANSAC parabola, screen
# detection, tWM/vWM, the C++ plugin wrapper, the perception log). Static and position-independent
# because it links into MODULE plugins. Depends on std, Eigen, toml++, agent.h and the header-only
# core types (core/Result.h, core/Rng.h) through the include path: it does not link saccade_core
# (not built position-independent; a plugin logs through saccade_host::log instead).
add_library(saccade_agent_sdk STATIC
  SpeedEstimator.cpp
  ScrollShift.cpp
  CharacterPrime.cpp
  ScanLine.cpp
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

# saccade_add_agent_plugin(NAME src...): a MODULE library libsaccade_agent_<NAME>.so in build/lib
# (where `saccade --agent NAME` looks), linked with the SDK. Hidden visibility (only
# saccade_agent_entry is exported) and -fno-gnu-unique so that dlclose really unloads it and a
# rebuilt plugin can be reloaded while the host runs.
function(saccade_add_agent_plugin name)
  add_library(saccade_agent_${name} MODULE ${ARGN})
  target_link_libraries(saccade_agent_${name} PRIVATE saccade_agent_sdk saccade_warnings)
  set_target_properties(saccade_agent_${name} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden
    C_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(saccade_agent_${name} PRIVATE $<$<COMPILE_LANGUAGE:CXX>:-fno-gnu-unique>)
  endif()
endfunction()
