# The ROS 1 bridge (only with CONCHRC_WITH_ROS): the bridge configuration, the ROS wall
# (bridge/ros_node.h) and `conchrc serve-ros` against a real rosmaster and a real roscpp
# subscriber.
find_package(nlohmann_json REQUIRED)
conchrc_add_test(bridge_tests
  SOURCES
    bag_writer_test.cc
    bridge_config_test.cc
    commanded_servos_test.cc
    robot_commands_test.cc
    ros_node_test.cc
    real_time_pacer_test.cc
    ros_wire_test.cc
    serve_ros_test.cc
    state_intake_test.cc
    twin_messages_test.cc
  LIBS conchrc::bridge nlohmann_json::nlohmann_json
  PRECOMPILE <nlohmann/json.hpp> <mujoco/mujoco.h> <Eigen/Core>
)
add_dependencies(bridge_tests conchrc)

# The real robots' transport (bridge/ros_hardware.h) over a real rosmaster: needs no conchrc.
conchrc_add_test(bridge_hardware_tests
  SOURCES ros_hardware_test.cc
  LIBS conchrc::bridge
)
target_compile_definitions(bridge_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>"
                                               CONCHRC_BAG_READER="${CMAKE_CURRENT_SOURCE_DIR}/bag_reader.py"
                                               CONCHRC_RAW_PUBLISHER="${CMAKE_CURRENT_SOURCE_DIR}/raw_publisher.py")

# The generated message headers and roscpp's serializer are ROS code: C++17 (see
# bridge/CMakeLists.txt), so their tests (the checksums; roscpp as the oracle of the bounded
# decoder, bridge/ros_wire.h) are an executable of their own rather than a conchrc_add_test
# (C++20) one.
add_executable(bridge_msgs_tests msg_checksum_test.cc ros_wire_oracle_test.cc)
set_target_properties(bridge_msgs_tests PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(bridge_msgs_tests PRIVATE conchrc::ros_options conchrc::bridge_msgs
                      conchrc::ros_wire GTest::gtest GTest::gtest_main)
target_compile_definitions(bridge_msgs_tests PRIVATE
  CONCHRC_MSG_MD5_FILE="${CONCHRC_MSG_MD5_FILE}")
gtest_discover_tests(bridge_msgs_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900
                     LABELS bridge_msgs_tests)

# `conchrc bridge` against serve-ros (child processes, a real rosmaster): its own binary.
conchrc_add_test(bridge_run_tests
  SOURCES bridge_run_test.cc
  LIBS conchrc::bridge nlohmann_json::nlohmann_json
)
add_dependencies(bridge_run_tests conchrc)
target_compile_definitions(bridge_run_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>"
                                                   CONCHRC_BAG_READER="${CMAKE_CURRENT_SOURCE_DIR}/bag_reader.py")
# the lost-master test stops its master: a process of its own (roscpp allows one node per process)
conchrc_add_test(bridge_master_tests
  SOURCES bridge_run_test.cc
  LIBS conchrc::bridge nlohmann_json::nlohmann_json
)
add_dependencies(bridge_master_tests conchrc)
target_compile_definitions(bridge_master_tests PRIVATE CONCHRC_EXECUTABLE="$<TARGET_FILE:conchrc>"
                                                       CONCHRC_BRIDGE_OWN_MASTER=1
                                                       CONCHRC_BAG_READER="${CMAKE_CURRENT_SOURCE_DIR}/bag_reader.py")
