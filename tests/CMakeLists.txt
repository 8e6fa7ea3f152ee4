find_package(GTest REQUIRED)
include(GoogleTest)

# One test executable per module (few, larger binaries build faster on two cores).
# conchrc_add_test(NAME SOURCES... LIBS ...)
# PRECOMPILE: third-party headers most of its sources parse, besides GoogleTest's (see
# conchrc_precompile in the root CMakeLists.txt).
function(conchrc_add_test name)
  cmake_parse_arguments(arg "" "" "SOURCES;LIBS;PRECOMPILE" ${ARGN})
  add_executable(${name} ${arg_SOURCES})
  conchrc_precompile(${name} <gtest/gtest.h> <gmock/gmock.h> ${arg_PRECOMPILE})
  target_link_libraries(${name} PRIVATE conchrc::options ${arg_LIBS} GTest::gtest GTest::gmock
                        GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/include)
  target_compile_definitions(${name} PRIVATE
    CONCHRC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    CONCHRC_MODELS_DIR="${CONCHRC_MODELS_DIR}")
  # LABELS: the binary, so that one binary's tests can be run alone (ctest -L, scripts/sanitize.sh)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 LABELS ${name})
endfunction()

set(conchrc_test_modules planning perception control twin app scenario)
if(CONCHRC_WITH_ROS)
  list(APPEND conchrc_test_modules bridge)
endif()
foreach(module ${conchrc_test_modules})
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt")
    add_subdirectory(${module})
  endif()
endforeach()

if(CONCHRC_BUILD_BENCHMARKS AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/benchmark/CMakeLists.txt")
  add_subdirectory(benchmark)
endif()
