# libFuzzer targets, one per parser (issue 20): built with -DCONCHRC_FUZZ=ON and clang++ in a
# build folder of their own (scripts/fuzz.sh builds and runs them). Each target calls the
# project's real parsing entry point, linked from the real module library; the whole project is
# then compiled with coverage instrumentation, AddressSanitizer and UndefinedBehaviorSanitizer
# (the root CMakeLists.txt adds them to conchrc::options).
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CONCHRC_FUZZ needs clang++ (libFuzzer): configure with "
          "-DCMAKE_CXX_COMPILER=clang++ (Debian 12: apt-get install clang)")
endif()

# conchrc_add_fuzzer(NAME SOURCE LIBS ...): executable fuzz_<NAME>.
function(conchrc_add_fuzzer name source)
  add_executable(fuzz_${name} ${source})
  target_link_libraries(fuzz_${name} PRIVATE conchrc::options ${ARGN})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(fuzz_${name} PRIVATE CONCHRC_MODELS_DIR="${CONCHRC_MODELS_DIR}"
    CONCHRC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
endfunction()

conchrc_add_fuzzer(text_graph text_graph_fuzz.cc conchrc::planning)
conchrc_add_fuzzer(yaml_graph yaml_graph_fuzz.cc conchrc::planning)
conchrc_add_fuzzer(cell cell_fuzz.cc conchrc::twin)
conchrc_add_fuzzer(scenario scenario_fuzz.cc conchrc::scenario)
conchrc_add_fuzzer(har_trial har_trial_fuzz.cc conchrc::perception)
conchrc_add_fuzzer(har_model har_model_fuzz.cc conchrc::perception)
conchrc_add_fuzzer(merge merge_fuzz.cc conchrc::report)
conchrc_add_fuzzer(graph_replay graph_replay_fuzz.cc conchrc::planning)
# The bridge's configuration is ROS-free (bridge/bridge_config.h), but bridge/ is built only
# with ROS, which the fuzz build is not: its one source is compiled into the target itself.
conchrc_add_fuzzer(bridge_config bridge_config_fuzz.cc conchrc::twin)
target_sources(fuzz_bridge_config PRIVATE "${PROJECT_SOURCE_DIR}/bridge/bridge_config.cc")
# The bridge's message handlers are ROS-free too (bridge/robot_commands.h: the twin's side of
# serve-ros; bridge/state_intake.h: the bridge's side): their sources likewise.
find_package(nlohmann_json REQUIRED)
conchrc_add_fuzzer(robot_commands robot_commands_fuzz.cc conchrc::twin
  nlohmann_json::nlohmann_json)
target_sources(fuzz_robot_commands PRIVATE "${PROJECT_SOURCE_DIR}/bridge/bridge_config.cc"
  "${PROJECT_SOURCE_DIR}/bridge/robot_commands.cc"
  "${PROJECT_SOURCE_DIR}/bridge/commanded_servos.cc"
  "${PROJECT_SOURCE_DIR}/bridge/twin_messages.cc")
conchrc_add_fuzzer(robot_states robot_states_fuzz.cc conchrc::twin)
target_sources(fuzz_robot_states PRIVATE "${PROJECT_SOURCE_DIR}/bridge/bridge_config.cc"
  "${PROJECT_SOURCE_DIR}/bridge/state_intake.cc")
# The same state messages, and every other type the bridge receives, as bytes on the wire: the
# bounded decoder (bridge/ros_wire.cc) is ROS-free too.
conchrc_add_fuzzer(ros_wire ros_wire_fuzz.cc conchrc::twin)
target_sources(fuzz_ros_wire PRIVATE "${PROJECT_SOURCE_DIR}/bridge/bridge_config.cc"
  "${PROJECT_SOURCE_DIR}/bridge/state_intake.cc" "${PROJECT_SOURCE_DIR}/bridge/ros_wire.cc")
