find_package(benchmark REQUIRED)

# One Google Benchmark executable per module: tests/benchmark/<module>_bench.cc.
foreach(module planning perception control twin)
  if(EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/${module}_bench.cc" AND TARGET conchrc_${module})
    add_executable(conchrc_${module}_bench ${module}_bench.cc)
    target_link_libraries(conchrc_${module}_bench PRIVATE conchrc::options conchrc::${module}
                          benchmark::benchmark benchmark::benchmark_main)
    target_compile_definitions(conchrc_${module}_bench PRIVATE
      CONCHRC_MODELS_DIR="${CONCHRC_MODELS_DIR}")
  endif()
endforeach()
