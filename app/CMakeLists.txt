find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

# The `conchrc` command: composition of every module. Nothing depends on app/.
add_executable(conchrc
  main.cc
  graph_command.cc
  cell_options.cc
  scenario_command.cc
  cell_commands.cc
  run_command.cc
  har_command.cc
  har_record.cc
  perception_command.cc
)
target_link_libraries(conchrc PRIVATE conchrc::options CLI11::CLI11 nlohmann_json::nlohmann_json)
target_link_libraries(conchrc PRIVATE conchrc::planning)
target_link_libraries(conchrc PRIVATE conchrc::twin)
target_link_libraries(conchrc PRIVATE conchrc::perception)
target_compile_definitions(conchrc PRIVATE
  CONCHRC_VERSION="${PROJECT_VERSION}"
  CONCHRC_DEFAULT_MODELS_DIR="${CONCHRC_MODELS_DIR}")

# Run reports and the multi-run machinery (events.jsonl, summary.json and Table I, timeline.svg,
# manifest.json, run folders, `conchrc merge`, --runs/--jobs/--shard): a library so that
# tests/app can test it.
find_package(mujoco REQUIRED)
add_library(conchrc_report
  report/planning_mode.cc
  report/event_log.cc
  report/action_intervals.cc
  report/run_summary.cc
  report/run_recorder.cc
  report/table_one.cc
  report/timeline_svg.cc
  report/string_format.cc
  report/manifest.cc
  report/run_folder.cc
  merge_command.cc
  batch.cc
  signals.cc
)
add_library(conchrc::report ALIAS conchrc_report)
target_link_libraries(conchrc_report
  PUBLIC conchrc::options CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE mujoco::mujoco)
target_compile_definitions(conchrc_report PRIVATE CONCHRC_VERSION="${PROJECT_VERSION}")
target_link_libraries(conchrc PRIVATE conchrc::report)

# The inspection scenario (`conchrc run`): composition of planning, control, perception and the
# twin; a library so that tests/scenario can run it end to end.
add_library(conchrc_scenario
  scenario/scenario_config.cc
  scenario/execution_adapter.cc
  scenario/predicted_costs.cc
  scenario/planning_costs.cc
  scenario/action_table.cc
  scenario/object_mask.cc
  scenario/inspection_station.cc
  scenario/simulated_operator.cc
  scenario/run_audit.cc
  scenario/scenario_run.cc
  scenario/twin_backend.cc
)
add_library(conchrc::scenario ALIAS conchrc_scenario)
target_link_libraries(conchrc_scenario
  PUBLIC conchrc::options conchrc::report conchrc::twin conchrc::perception conchrc::planning
         conchrc::control nlohmann_json::nlohmann_json)
target_link_libraries(conchrc PRIVATE conchrc::scenario)

# The evaluation harness of `conchrc perception` and `conchrc har record`: the inspection
# evaluated on the twin's renders, the operator's HAR trials; measurement code, not the twin.
add_library(conchrc_evaluation
  evaluation/inspection_evaluation.cc
  evaluation/lookalike_trials.cc
  evaluation/operator_session.cc
  evaluation/operator_trials.cc
)
add_library(conchrc::evaluation ALIAS conchrc_evaluation)
target_link_libraries(conchrc_evaluation
  PUBLIC conchrc::options conchrc::twin conchrc::perception conchrc::scenario)
target_link_libraries(conchrc PRIVATE conchrc::evaluation)

# `conchrc bench` (app/bench_command.cc): the helpers that run and read MuJoCo's sample programs
# and other child processes, a library so that tests/app can test them.
add_library(conchrc_bench_tools
  bench/process.cc
  bench/mujoco_samples.cc
  bench/measurement.cc
  bench/bench_report.cc
)
add_library(conchrc::bench_tools ALIAS conchrc_bench_tools)
target_link_libraries(conchrc_bench_tools PUBLIC conchrc::options nlohmann_json::nlohmann_json
                                          PRIVATE conchrc::report)
# each benchmark in its own pair (app/bench/*_bench.h), the child runs they compare against
target_sources(conchrc PRIVATE bench_command.cc bench/planning_bench.cc bench/machine_bench.cc
                               bench/physics_bench.cc bench/render_bench.cc bench/memory_bench.cc
                               bench/scenario_bench.cc bench/reference_runs.cc)
target_link_libraries(conchrc PRIVATE conchrc::bench_tools)

# Seeing a run (`conchrc run --video`, `conchrc view`): recording, overlay, tiling; a library so
# that tests/app can test it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio)
# The encoders (MP4 video, `conchrc render`'s stills) in a module opened with dlopen when first
# used: OpenCV's videoio and imgcodecs and FFmpeg's libraries cost about 58 MB of resident memory
# at load (video/codec_module.h, issue 19). H.264 with x264's preset chosen (video/h264_encoder.h:
# why not OpenCV's writer) in a library of its own for its test.
pkg_check_modules(CONCHRC_AV REQUIRED IMPORTED_TARGET libavformat libavcodec libavutil)
add_library(conchrc_h264 STATIC video/h264_encoder.cc)
set_target_properties(conchrc_h264 PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(conchrc_h264 PUBLIC conchrc::options opencv_core opencv_imgproc
                                   PRIVATE PkgConfig::CONCHRC_AV)
add_library(conchrc_codecs MODULE video/codecs.cc)
target_link_libraries(conchrc_codecs PRIVATE conchrc::options conchrc_h264 opencv_imgcodecs
                                             opencv_videoio)
add_library(conchrc_video
  video/video_options.cc
  video/overlay.cc
  video/frame_composer.cc
  video/codec_module.cc
  video/frame_sink.cc
  video/run_video.cc
  video/video_batch.cc
)
add_library(conchrc::video ALIAS conchrc_video)
target_link_libraries(conchrc_video
  PUBLIC conchrc::options conchrc::scenario conchrc::report conchrc::twin CLI11::CLI11
         opencv_core opencv_imgproc
  PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(conchrc_video PRIVATE
  CONCHRC_CODEC_MODULE="$<TARGET_FILE:conchrc_codecs>")
add_dependencies(conchrc_video conchrc_codecs)
target_link_libraries(conchrc PRIVATE conchrc::video)

# `conchrc calibrate` (issue 16): the target, the fit and the report in a library so that
# tests/app can test them; the command runs its candidates through `conchrc run`.
add_library(conchrc_calibrate
  calibrate_target.cc
  calibrate_fit.cc
  calibrate_report.cc
)
add_library(conchrc::calibrate ALIAS conchrc_calibrate)
target_link_libraries(conchrc_calibrate
  PUBLIC conchrc::options conchrc::report conchrc::scenario nlohmann_json::nlohmann_json)
target_sources(conchrc PRIVATE calibrate_command.cc)
target_link_libraries(conchrc PRIVATE conchrc::calibrate)

# `conchrc view`: the live viewer (GLFW, Debian's libglfw3-dev).
find_package(glfw3 REQUIRED)
target_sources(conchrc PRIVATE view_command.cc video/viewer.cc)
target_link_libraries(conchrc PRIVATE glfw)

# `conchrc serve-ros` (issue 14): only when the ROS 1 bridge is built (CONCHRC_WITH_ROS).
if(TARGET conchrc::bridge)
  target_sources(conchrc PRIVATE serve_ros_command.cc serve_ros_operator.cc bridge_command.cc
                                 bridge_backend.cc bridge_operator.cc)
  target_link_libraries(conchrc PRIVATE conchrc::bridge)
  target_compile_definitions(conchrc PRIVATE CONCHRC_WITH_ROS=1)
endif()
conchrc_precompile(conchrc <CLI/CLI.hpp> <nlohmann/json.hpp> <mujoco/mujoco.h> <Eigen/Core>)
conchrc_precompile(conchrc_report <nlohmann/json.hpp> <mujoco/mujoco.h>)
conchrc_precompile(conchrc_scenario <nlohmann/json.hpp> <mujoco/mujoco.h> <Eigen/Core>
                   <opencv2/core.hpp>)
conchrc_precompile(conchrc_video <CLI/CLI.hpp> <nlohmann/json.hpp> <opencv2/core.hpp>)
