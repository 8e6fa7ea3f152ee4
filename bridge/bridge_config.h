// The bridge configuration: how the twin's robots, the operator's watch and the tracked bodies
// meet the real cell's ROS 1 interfaces (issue 14). Used by `conchrc serve-ros` (the twin behind
// the robots' topics) and `conchrc bridge` (the planners driving the real robots).
//
// Read from a YAML file (models/bridge/paper_cell.yaml documents every key) and validated like
// the cell file (twin/yaml_reader.h): unknown and duplicate keys are refused, and every error
// names the file, the line and the dotted key with what was expected (BridgeConfigError, a
// std::invalid_argument: exit code 2 in the CLI). Every option has a default: the paper's cell
// with the real robots' topic names (robot-facts.md, "ROS 1 interface"). No ROS type here.
//
// Units: seconds, hertz, radians, metres. Topic names are ROS graph names (relative ones, such as
// the youBot driver's `cmd_vel`, resolve in the node's namespace).
#ifndef CONCHRC_BRIDGE_BRIDGE_CONFIG_H_
#define CONCHRC_BRIDGE_BRIDGE_CONFIG_H_

#include <cstdint>
#include <string>
#include <vector>

#include "twin/yaml_reader.h"

namespace conchrc::bridge {

// Bad bridge file: "file:line: key: what was expected".
using BridgeConfigError = twin::ConfigError;

// One joint of the twin and the name the real robot's driver gives it.
struct JointMapping {
  std::string twin;   // MuJoCo joint name in the assembled cell (the URDF's joint name)
  std::string robot;  // name in the robot's JointState / JointCommand / JointValue.joint_uri
  int line = 0;       // line in the file (0: a default), for errors found against the cell
};

// A tracked body of the motion-capture system and the twin body it stands for.
struct BodyMapping {
  std::string mocap;  // rigid-body name in the motion-capture system (topic component)
  std::string twin;   // MuJoCo body name (e.g. "object_0", "faulty_box")
  int line = 0;
};

struct BaxterBridgeConfig {
  // Topics (robot-facts.md, Baxter "ROS 1 interface").
  std::string left_joint_command = "/robot/limb/left/joint_command";    // JointCommand
  std::string right_joint_command = "/robot/limb/right/joint_command";  // JointCommand
  std::string joint_states = "/robot/joint_states";                     // sensor_msgs/JointState
  std::string left_gripper_command = "/robot/end_effector/left_gripper/command";
  std::string right_gripper_command = "/robot/end_effector/right_gripper/command";
  std::string left_gripper_state = "/robot/end_effector/left_gripper/state";
  std::string right_gripper_state = "/robot/end_effector/right_gripper/state";
  std::string head_pan = "/robot/head/command_head_pan";   // HeadPanCommand
  std::string head_camera = "/cameras/head_camera/image";  // sensor_msgs/Image
  std::string enable = "/robot/set_super_enable";          // std_msgs/Bool
  std::string state = "/robot/state";                      // baxter_core_msgs/AssemblyState
  // `conchrc bridge` sends enable after Baxter's first state and refuses to command unless the
  // state reads enabled within this time [s wall], (0, 600].
  double enable_timeout = 5.0;
  std::uint32_t gripper_id = 65538;  // the electric gripper's EndEffectorCommand/State id
  // Twin joint -> Baxter joint names, file order. Default: the 7 joints of each arm, head_pan
  // and the four finger joints, with the same names (the twin's URDF uses Baxter's).
  std::vector<JointMapping> joints;
  // The twin camera published as the head camera, its size [px] and rate [Hz] (the vendor's
  // simulator: 800x800 at 30 Hz; smaller costs less to render). width, height in 16 .. 4096.
  std::string camera = "head_camera";
  int camera_width = 800;
  int camera_height = 800;
  double camera_rate = 30.0;  // (0, 100]
};

struct YoubotBridgeConfig {
  // Topics (robot-facts.md, youBot "ROS 1 interface"; relative, as the driver publishes them).
  std::string cmd_vel = "cmd_vel";            // geometry_msgs/Twist
  std::string odom = "odom";                  // nav_msgs/Odometry
  std::string joint_states = "joint_states";  // sensor_msgs/JointState
  std::string arm_position_command = "arm_1/arm_controller/position_command";  // JointPositions
  std::string arm_velocity_command = "arm_1/arm_controller/velocity_command";  // JointVelocities
  std::string gripper_position_command = "arm_1/gripper_controller/position_command";
  // Unit strings the driver checks; a value with another unit is dropped.
  std::string position_unit = "rad";
  std::string velocity_unit = "s^-1 rad";
  std::string gripper_unit = "m";
  double gripper_max = 0.0115;  // travel per finger [m], (0, 0.1]
  std::string odom_frame = "odom";
  std::string base_frame = "base_footprint";
  // Twin joint -> youBot joint names: arm_joint_1..5, gripper_finger_joint_l/r (same names).
  // The twin's planar base joints (base_x, base_y, base_theta) are driven by cmd_vel and
  // reported by odom, not listed here.
  std::vector<JointMapping> joints;
  std::string base_x = "base_x";          // twin slide joint along world x
  std::string base_y = "base_y";          // twin slide joint along world y
  std::string base_theta = "base_theta";  // twin hinge joint about z
};

struct LimitsConfig {
  // The paper's caps: every arm joint of both robots 0.6 rad/s; the base 0.4 m/s, 0.3 rad/s.
  double arm_joint_velocity = 0.6;     // [rad/s], (0, 10]
  double base_linear_velocity = 0.4;   // [m/s], (0, 5]
  double base_angular_velocity = 0.3;  // [rad/s], (0, 10]
  double head_pan_velocity = 0.6;      // [rad/s] at speed_ratio 1, (0, 10]
};

struct MotionCaptureConfig {
  // geometry_msgs/PoseStamped per tracked body on `<prefix>/<mocap name>/<suffix>`, as
  // motion-capture ROS drivers publish (vrpn_client_ros: /vrpn_client_node/<body>/pose).
  std::string topic_prefix = "/vrpn_client_node";
  std::string topic_suffix = "pose";
  std::string frame_id = "world";   // the poses' frame: the twin's world frame
  double rate = 100.0;              // [Hz], (0, 1000]
  std::vector<BodyMapping> bodies;  // default: object_0..3, faulty_box, non_faulty_box
};

struct OperatorImuConfig {
  std::string topic = "/watch/imu";  // sensor_msgs/Imu of the operator's smartwatch
  std::string frame_id = "watch";
};

struct BridgeConfig {
  std::string source;  // file the config was read from ("<defaults>" when none)

  double control_rate = 100.0;      // bridge command rate [Hz], (0, 1000]; Baxter's default 100 Hz
  double joint_state_rate = 100.0;  // serve-ros: joint states, gripper states, odom [Hz]
  // serve-ros: simulated seconds per wall second, (0, 100]; /clock is published as it advances.
  double real_time_factor = 1.0;
  double clock_rate = 100.0;  // serve-ros: /clock messages per simulated second, (0, 1000]
  // Joint states older than this stop the robots (bridge watchdog) [s], (0, 10].
  double watchdog_age = 0.1;
  // serve-ros: a velocity command not renewed within this time stops its joints [s], (0, 10].
  double command_timeout = 0.2;
  // Divergence monitor: a joint's measured position off the twin's one-period prediction by
  // more than `bound` [rad or m], (0, 10], for longer than `time` [s], [0, 60], is an event.
  double divergence_bound = 0.05;
  double divergence_time = 0.5;

  BaxterBridgeConfig baxter;
  YoubotBridgeConfig youbot;
  LimitsConfig limits;
  MotionCaptureConfig motion_capture;
  OperatorImuConfig operator_imu;
};

// The defaults above, with the default joint and body mappings filled in.
BridgeConfig DefaultBridgeConfig();

// Parses YAML text; `source` names it in errors. Throws BridgeConfigError.
BridgeConfig ParseBridgeConfig(const std::string& yaml_text, const std::string& source);

// Reads a bridge file (a regular file under 1 MiB). Throws BridgeConfigError.
BridgeConfig LoadBridgeConfig(const std::string& path);

// The shipped file for the paper's cell (models/bridge/paper_cell.yaml under `models_dir`).
std::string DefaultBridgeConfigPath(const std::string& models_dir);

// Whether `name` is a valid ROS 1 graph resource name: non-empty, [A-Za-z0-9_/~], the first
// character a letter, '/' or '~', no '//' and no trailing '/'.
bool IsValidRosName(const std::string& name);

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_BRIDGE_CONFIG_H_
