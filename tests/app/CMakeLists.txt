find_package(EXPAT REQUIRED)

# The child process of the --jobs tests: synthetic runs through app::RunBatch.
add_executable(app_batch_child batch_child.cc)
target_link_libraries(app_batch_child PRIVATE conchrc::options conchrc::report)
target_include_directories(app_batch_child PRIVATE ${PROJECT_SOURCE_DIR}/tests/include)

conchrc_add_test(app_tests
  SOURCES
    event_log_test.cc
    run_summary_test.cc
    table_one_test.cc
    timeline_svg_test.cc
    string_format_test.cc
    run_folder_test.cc
    manifest_test.cc
    batch_test.cc
    merge_test.cc
    report_reader_fuzz_test.cc
  LIBS conchrc::report EXPAT::EXPAT
  PRECOMPILE <CLI/CLI.hpp> <nlohmann/json.hpp> <mujoco/mujoco.h>
)
add_dependencies(app_tests app_batch_child)
target_compile_definitions(app_tests PRIVATE
  CONCHRC_BATCH_CHILD="$<TARGET_FILE:app_batch_child>")

# `conchrc bench --quick` end to end, and the helpers bench runs MuJoCo's sample programs with.
find_package(nlohmann_json REQUIRED)
conchrc_add_test(app_bench_tests
  SOURCES bench_test.cc bench_report_test.cc
  LIBS conchrc::bench_tools nlohmann_json::nlohmann_json
)
add_dependencies(app_bench_tests conchrc)
target_compile_definitions(app_bench_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>")

# Reliability: real signals to real child processes (app/signals.h), exit codes of `conchrc run`,
# outputs written all or nothing (perception/output_file.h).
add_executable(app_signal_child signal_child.cc)
target_link_libraries(app_signal_child PRIVATE conchrc::options conchrc::report)
conchrc_add_test(app_reliability_tests
  SOURCES reliability_test.cc output_file_test.cc input_limits_test.cc har_cli_test.cc
  LIBS conchrc::report conchrc::perception nlohmann_json::nlohmann_json
)
add_dependencies(app_reliability_tests app_signal_child conchrc)
target_compile_definitions(app_reliability_tests PRIVATE
  CONCHRC_SIGNAL_CHILD="$<TARGET_FILE:app_signal_child>"
  CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>")

# The evaluation harness (app/evaluation): rendered inspections and the operator's HAR trials.
conchrc_add_test(evaluation_tests
  SOURCES
    inspection_evaluation_test.cc
    operator_trials_test.cc
  LIBS conchrc::evaluation
)

# `conchrc run --video` and `conchrc view` (app/video): options, overlay, recordings and the viewer
# through the executable.
find_package(OpenCV REQUIRED COMPONENTS imgcodecs videoio)  # the tests read what was written
conchrc_add_test(video_tests
  SOURCES video_test.cc viewer_test.cc frame_sink_test.cc h264_encoder_test.cc
          codec_module_test.cc
  LIBS conchrc::video conchrc::bench_tools conchrc_h264 opencv_imgcodecs opencv_videoio
  PRECOMPILE <opencv2/core.hpp> <nlohmann/json.hpp> <mujoco/mujoco.h>
)
add_dependencies(video_tests conchrc)
target_compile_definitions(video_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>")

# `conchrc calibrate` (issue 16 part 2): targets, the fit's steps, and end to end through the
# executable (bad targets, a fit that recovers known parameters on a one-object cell).
conchrc_add_test(calibrate_tests
  SOURCES calibrate_test.cc
  LIBS conchrc::calibrate conchrc::bench_tools
)
add_dependencies(calibrate_tests conchrc)
target_compile_definitions(calibrate_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>")
