cmake_minimum_required(VERSION 3.25)
project(conchrc VERSION 0.1.0 DESCRIPTION "ConcHRC digital twin for human-robot collaboration"
        LANGUAGES CXX)

option(CONCHRC_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI does)" OFF)
option(CONCHRC_BUILD_TESTS "Build the GoogleTest suites" ON)
option(CONCHRC_BUILD_BENCHMARKS "Build the Google Benchmark suites" ON)
option(CONCHRC_ENABLE_ASAN "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CONCHRC_ENABLE_TSAN "Build with ThreadSanitizer (scripts/sanitize.sh tsan)" OFF)
option(CONCHRC_FUZZ "Build the libFuzzer targets in fuzz/ (needs clang++; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Every dependency is a Debian 12 package (scripts/install-deps.sh installs them).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)

# Flags shared by every project target.
add_library(conchrc_options INTERFACE)
add_library(conchrc::options ALIAS conchrc_options)
target_compile_features(conchrc_options INTERFACE cxx_std_20)
target_include_directories(conchrc_options INTERFACE ${PROJECT_SOURCE_DIR})
target_compile_options(conchrc_options INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Wunused
                       -Woverloaded-virtual -Wnull-dereference)
if(CONCHRC_WARNINGS_AS_ERRORS)
  target_compile_options(conchrc_options INTERFACE -Werror)
endif()
if(CONCHRC_ENABLE_ASAN)
  target_compile_options(conchrc_options INTERFACE -fsanitize=address,undefined
                         -fno-omit-frame-pointer)
  target_link_options(conchrc_options INTERFACE -fsanitize=address,undefined)
endif()
if(CONCHRC_ENABLE_TSAN)
  target_compile_options(conchrc_options INTERFACE -fsanitize=thread -fno-omit-frame-pointer)
  target_link_options(conchrc_options INTERFACE -fsanitize=thread)
endif()
if(CONCHRC_FUZZ)
  # Coverage for libFuzzer and the sanitizers a finding is reported by, in every project target
  # (fuzz/CMakeLists.txt links the fuzzer's main into the fuzz_* executables only).
  target_compile_options(conchrc_options INTERFACE -fsanitize=fuzzer-no-link,address,undefined
                         -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  target_link_options(conchrc_options INTERFACE -fsanitize=address,undefined)
endif()

# Precompiled headers: the third-party headers a module's sources all parse (Eigen, MuJoCo,
# OpenCV, nlohmann/json, CLI11, GoogleTest) are parsed once per target instead of once per
# source, which is about half of a cold build's compile time. A target with few sources is not
# worth its header's own compile. With ccache, set sloppiness=pch_defines,time_macros (see
# DEVELOPERS.md) or every source that uses a precompiled header is compiled uncached.
option(CONCHRC_PRECOMPILED_HEADERS "Precompile the heavy third-party headers per target" ON)
function(conchrc_precompile target)
  get_target_property(sources ${target} SOURCES)
  list(LENGTH sources source_count)
  if(CONCHRC_PRECOMPILED_HEADERS AND source_count GREATER_EQUAL 4)
    target_precompile_headers(${target} PRIVATE <algorithm> <memory> <string> <vector> ${ARGN})
  endif()
endfunction()

# Where the shipped data (robot models, cell and graph files) lives when running from the build.
set(CONCHRC_MODELS_DIR "${PROJECT_SOURCE_DIR}/models" CACHE PATH "Directory of the shipped models")

# The ROS 1 bridge (issue 14): on when Debian's roscpp is found (pkg-config; Debian ships no
# catkin-free CMake config for it). Without it every other module builds and tests the same.
pkg_check_modules(CONCHRC_ROSCPP QUIET roscpp)
if(CONCHRC_ROSCPP_FOUND)
  set(conchrc_with_ros_default ON)
else()
  set(conchrc_with_ros_default OFF)
endif()
option(CONCHRC_WITH_ROS "Build the ROS 1 bridge (bridge/, conchrc serve-ros)"
       ${conchrc_with_ros_default})

# Modules, in dependency order: planning and perception depend on nothing of the project,
# control on MuJoCo, twin on control, bridge (only with CONCHRC_WITH_ROS) on twin, app on
# everything.
set(conchrc_modules planning perception control twin)
if(CONCHRC_WITH_ROS)
  list(APPEND conchrc_modules bridge)
endif()
list(APPEND conchrc_modules app)
foreach(module ${conchrc_modules})
  if(EXISTS "${PROJECT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

if(CONCHRC_FUZZ)
  add_subdirectory(fuzz)
endif()

if(CONCHRC_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
