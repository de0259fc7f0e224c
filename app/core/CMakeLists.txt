# app/core: parameter registry, result/error type, logging, clock, RNG. Depends on std, toml++.
add_library(saccade_core STATIC Assets.cpp Clock.cpp FileIO.cpp Log.cpp Params.cpp)
target_include_directories(saccade_core PUBLIC ${PROJECT_SOURCE_DIR}/app)
target_compile_definitions(saccade_core PRIVATE SACCADE_ASSET_DIR="${PROJECT_SOURCE_DIR}/assets")
target_link_libraries(saccade_core PUBLIC Threads::Threads PRIVATE PkgConfig::TOMLPP saccade_warnings)
