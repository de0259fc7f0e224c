# Saccade — top-level build. Layout and dependency rules: see README and the design (app/, games/, shaders/, tests/).
cmake_minimum_required(VERSION 3.25)
project(saccade VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
option(SACCADE_WERROR "Treat warnings as errors (on in CI)" OFF)
option(SACCADE_TESTS "Build the test suite" ON)
# Developer shortcut: build only app/core and games/ (no Vulkan, OpenCV or host program).
option(SACCADE_GAMES_ONLY "Build only app/core and the reference games" OFF)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(Warnings)
include(Shaders)

find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
pkg_check_modules(TOMLPP REQUIRED IMPORTED_TARGET tomlplusplus)
find_package(doctest REQUIRED)
if(NOT SACCADE_GAMES_ONLY)
  find_package(Vulkan REQUIRED)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
endif()

# Every binary lands directly in build/ (build/saccade, build/saccade-game).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_subdirectory(app/core)
add_subdirectory(games)
if(NOT SACCADE_GAMES_ONLY)
  add_subdirectory(shaders)
  add_subdirectory(app/gpu)
  add_subdirectory(app/vision)
  add_subdirectory(app/host)
endif()

if(SACCADE_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
