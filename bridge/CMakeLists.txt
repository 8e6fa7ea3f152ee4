# The ROS 1 bridge (issue 14), built only with CONCHRC_WITH_ROS: the robots' message types
# generated from bridge/msg, the bridge configuration, `conchrc serve-ros` (the twin behind the
# robots' ROS interfaces) and `conchrc bridge`. Every dependency is a Debian 12 package
# (scripts/install-deps.sh). Nothing above control/'s hardware interface sees a ROS type.
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
pkg_check_modules(CONCHRC_ROS REQUIRED IMPORTED_TARGET
  roscpp std_msgs sensor_msgs geometry_msgs nav_msgs rosgraph_msgs)
# cv_bridge (images into OpenCV, for the bridge's head camera): its own target, so that serve-ros
# does not link OpenCV's sixty libraries twice.
pkg_check_modules(CONCHRC_CV_BRIDGE REQUIRED IMPORTED_TARGET cv_bridge)

# Debian's gencpp and genmsg are Python modules of Debian's own python3 (a python3 earlier on
# PATH, e.g. pyenv's, does not see them).
set(CONCHRC_ROS_PYTHON "/usr/bin/python3" CACHE FILEPATH
    "Python interpreter with Debian's python3-genmsg and python3-gencpp")
execute_process(COMMAND "${CONCHRC_ROS_PYTHON}" -c "import genmsg, gencpp, em"
                RESULT_VARIABLE conchrc_genmsg_missing OUTPUT_QUIET ERROR_QUIET)
if(conchrc_genmsg_missing)
  message(FATAL_ERROR "CONCHRC_WITH_ROS: ${CONCHRC_ROS_PYTHON} cannot import genmsg, gencpp and "
          "em (install python3-genmsg python3-gencpp python3-empy: scripts/install-deps.sh), or "
          "configure with -DCONCHRC_WITH_ROS=OFF")
endif()
set(CONCHRC_GENCPP_SCRIPT "/usr/lib/gencpp/gen_cpp.py" CACHE FILEPATH "gencpp's generator")
set(CONCHRC_GENCPP_TEMPLATES "/usr/share/gencpp" CACHE PATH "gencpp's msg.h.template folder")

# The robot-specific messages (not packaged by Debian): one header per .msg, generated into the
# build tree with gencpp, and genmsg's MD5 of every definition computed independently
# (bridge/msg_md5.py) for tests/bridge to compare with the headers' and the robots' own.
set(conchrc_msg_packages baxter_core_msgs brics_actuator)
set(conchrc_msg_root "${CMAKE_CURRENT_SOURCE_DIR}/msg")
set(conchrc_msg_include "${CMAKE_CURRENT_BINARY_DIR}/generated/include")
set(conchrc_msg_search_path)
set(conchrc_msg_md5_args)
foreach(package ${conchrc_msg_packages})
  list(APPEND conchrc_msg_search_path -I "${package}:${conchrc_msg_root}/${package}")
  list(APPEND conchrc_msg_md5_args "${package}:${conchrc_msg_root}/${package}")
endforeach()
set(conchrc_msg_headers)
set(conchrc_msg_files)
foreach(package ${conchrc_msg_packages})
  file(GLOB package_msgs CONFIGURE_DEPENDS "${conchrc_msg_root}/${package}/*.msg")
  list(APPEND conchrc_msg_files ${package_msgs})
  foreach(msg ${package_msgs})
    get_filename_component(name "${msg}" NAME_WE)
    set(header "${conchrc_msg_include}/${package}/${name}.h")
    # a message may use any message of its package (JointPositions: Poison, JointValue)
    add_custom_command(
      OUTPUT "${header}"
      COMMAND "${CONCHRC_ROS_PYTHON}" "${CONCHRC_GENCPP_SCRIPT}" "${msg}" -p ${package}
              -o "${conchrc_msg_include}/${package}" -e "${CONCHRC_GENCPP_TEMPLATES}"
              ${conchrc_msg_search_path}
      DEPENDS ${package_msgs} "${CONCHRC_GENCPP_SCRIPT}"
      COMMENT "gencpp ${package}/${name}"
      VERBATIM)
    list(APPEND conchrc_msg_headers "${header}")
  endforeach()
endforeach()
set(CONCHRC_MSG_MD5_FILE "${CMAKE_CURRENT_BINARY_DIR}/generated/msg_md5.txt" CACHE INTERNAL "")
add_custom_command(
  OUTPUT "${CONCHRC_MSG_MD5_FILE}"
  COMMAND "${CONCHRC_ROS_PYTHON}" "${CMAKE_CURRENT_SOURCE_DIR}/msg_md5.py"
          "${CONCHRC_MSG_MD5_FILE}" ${conchrc_msg_md5_args}
  DEPENDS ${conchrc_msg_files} "${CMAKE_CURRENT_SOURCE_DIR}/msg_md5.py"
  COMMENT "genmsg MD5 of the bridge's messages"
  VERBATIM)
add_custom_target(conchrc_bridge_msgs_generate
  DEPENDS ${conchrc_msg_headers} "${CONCHRC_MSG_MD5_FILE}")

# The generated headers and ROS: include them as <baxter_core_msgs/JointCommand.h>. SYSTEM, as
# generated and ROS code does not pass the project's warnings.
add_library(conchrc_bridge_msgs INTERFACE)
add_library(conchrc::bridge_msgs ALIAS conchrc_bridge_msgs)
target_include_directories(conchrc_bridge_msgs SYSTEM INTERFACE "${conchrc_msg_include}")
target_link_libraries(conchrc_bridge_msgs INTERFACE PkgConfig::CONCHRC_ROS)
add_dependencies(conchrc_bridge_msgs conchrc_bridge_msgs_generate)

# Debian 12's roscpp headers do not compile as C++20 (ros/serialization.h uses
# std::allocator<T>::rebind, removed in C++20), so the code that includes them is C++17, with the
# project's warnings but not its cxx_std_20 requirement: conchrc::ros_options.
get_target_property(conchrc_warning_flags conchrc_options INTERFACE_COMPILE_OPTIONS)
get_target_property(conchrc_link_flags conchrc_options INTERFACE_LINK_OPTIONS)
add_library(conchrc_ros_options INTERFACE)
add_library(conchrc::ros_options ALIAS conchrc_ros_options)
target_compile_options(conchrc_ros_options INTERFACE ${conchrc_warning_flags})
if(conchrc_link_flags)
  target_link_options(conchrc_ros_options INTERFACE ${conchrc_link_flags})
endif()
target_include_directories(conchrc_ros_options INTERFACE ${PROJECT_SOURCE_DIR})

# The plain messages' wire format, decoded with bounds (bridge/ros_wire.h): no ROS. Compiled as
# C++20, its header valid C++17: conchrc::options (cxx_std_20) stays private, so that the C++17
# ROS code can link it.
add_library(conchrc_ros_wire ros_wire.cc)
add_library(conchrc::ros_wire ALIAS conchrc_ros_wire)
target_link_libraries(conchrc_ros_wire PUBLIC conchrc::ros_options PRIVATE conchrc::options)

# The ROS wall (bridge/ros_node.h): roscpp behind plain C++ messages (bridge/ros_messages.h).
add_library(conchrc_ros_io ros_node.cc bag_writer.cc)
add_library(conchrc::ros_io ALIAS conchrc_ros_io)
set_target_properties(conchrc_ros_io PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_link_libraries(conchrc_ros_io
  PUBLIC conchrc::ros_options conchrc_ros_wire
  PRIVATE conchrc::bridge_msgs)

# The bridge library (C++20, no ROS header): configuration, serve-ros, the bridge.
add_library(conchrc_bridge
  bridge_config.cc
  commanded_servos.cc
  grasp_holds.cc
  robot_commands.cc
  ros_hardware.cc
  serve_ros.cc
  state_intake.cc
  twin_messages.cc
)
add_library(conchrc::bridge ALIAS conchrc_bridge)
target_link_libraries(conchrc_bridge
  PUBLIC conchrc::options conchrc::twin conchrc::ros_io yaml-cpp
  PRIVATE nlohmann_json::nlohmann_json)
conchrc_precompile(conchrc_bridge <mujoco/mujoco.h> <Eigen/Core>)
