// Plain C++ mirrors of the ROS 1 messages the bridge and serve-ros exchange with the robots (no
// ROS type: see bridge/ros_node.h for why). Each struct carries exactly the fields of its ROS
// message that the cell uses; bridge/ros_node.cc converts field by field. Valid C++17 and C++20.
//
// Times are seconds on the ROS clock (simulated time when /use_sim_time is set); 0 means unset.
// Frames and units are the ROS messages' own (REP 103: metres, radians, x forward, z up;
// quaternions here are (w, x, y, z)).
#ifndef CONCHRC_BRIDGE_ROS_MESSAGES_H_
#define CONCHRC_BRIDGE_ROS_MESSAGES_H_

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace conchrc::bridge {

struct Header {
  double stamp = 0.0;  // [s]
  std::string frame_id;
};

// rosgraph_msgs/Clock on /clock.
struct ClockMsg {
  double clock = 0.0;  // [s]
};

// std_msgs/Bool (Baxter's /robot/set_super_enable).
struct BoolMsg {
  bool data = false;
};

// std_msgs/String (the planners' state as JSON for people watching).
struct StringMsg {
  std::string data;
};

// sensor_msgs/JointState: names with positions [rad or m], velocities, efforts (either may be
// empty, as in ROS).
struct JointStateMsg {
  Header header;
  std::vector<std::string> name;
  std::vector<double> position;
  std::vector<double> velocity;
  std::vector<double> effort;
};

// baxter_core_msgs/JointCommand. mode: 1 position, 2 velocity, 3 torque, 4 raw position.
struct JointCommandMsg {
  static constexpr std::int32_t kPositionMode = 1;
  static constexpr std::int32_t kVelocityMode = 2;
  static constexpr std::int32_t kTorqueMode = 3;
  static constexpr std::int32_t kRawPositionMode = 4;
  std::int32_t mode = kVelocityMode;
  std::vector<double> command;  // [rad/s] in velocity mode, [rad] in position mode
  std::vector<std::string> names;
};

// baxter_core_msgs/EndEffectorCommand: command "go" with args {"position": 0..100} (0 closed),
// "grip", "release", "calibrate", ...
struct EndEffectorCommandMsg {
  std::uint32_t id = 0;
  std::string command;
  std::string args;  // JSON
  std::string sender;
  std::uint32_t sequence = 0;
};

// baxter_core_msgs/EndEffectorState (STATE_FALSE 0, STATE_TRUE 1, STATE_UNKNOWN 2; position and
// force 0..100).
struct EndEffectorStateMsg {
  double timestamp = 0.0;  // [s]
  std::uint32_t id = 0;
  std::uint8_t enabled = 0, calibrated = 0, ready = 0, moving = 0, gripping = 0, missed = 0,
               error = 0, reverse = 0;
  float position = 0.0f;  // 0 closed .. 100 open
  float force = 0.0f;
  std::string state;  // JSON
  std::string command;
  std::string command_sender;
  std::uint32_t command_sequence = 0;
};

// baxter_core_msgs/HeadPanCommand (enable_pan_request: 0 disable, 1 enable, 2 void).
struct HeadPanCommandMsg {
  float target = 0.0f;       // [rad]
  float speed_ratio = 0.0f;  // 0 .. 1
  std::uint8_t enable_pan_request = 2;
};

// baxter_core_msgs/AssemblyState on Baxter's /robot/state: whether the robot is enabled
// (/robot/set_super_enable), e-stopped (estop_button: 0 unpressed, 1 pressed, 2 unknown,
// 3 released; estop_source: 0 none, 1 user, 2 unknown, 3 fault, 4 brain) or in error.
struct AssemblyStateMsg {
  std::uint8_t ready = 0, enabled = 0, stopped = 0, error = 0;
  std::uint8_t estop_button = 0, estop_source = 0;
};

// geometry_msgs/Twist (youBot cmd_vel: linear.x forward, linear.y left, angular.z CCW).
struct TwistMsg {
  std::array<double, 3> linear{};   // [m/s]
  std::array<double, 3> angular{};  // [rad/s]
};

// geometry_msgs/Pose.
struct PoseMsg {
  std::array<double, 3> position{};                       // [m]
  std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
};

// nav_msgs/Odometry (pose in header.frame_id, twist in child_frame_id; covariances left zero).
struct OdometryMsg {
  Header header;
  std::string child_frame_id;
  PoseMsg pose;
  TwistMsg twist;
};

// geometry_msgs/PoseStamped (motion capture: one per tracked body).
struct PoseStampedMsg {
  Header header;
  PoseMsg pose;
};

// sensor_msgs/Imu. Covariance row-major 3x3; element 0 = -1 means "not provided" (ROS's rule).
struct ImuMsg {
  Header header;
  std::array<double, 4> orientation{1.0, 0.0, 0.0, 0.0};  // (w, x, y, z)
  std::array<double, 9> orientation_covariance{-1.0};
  std::array<double, 3> angular_velocity{};  // [rad/s]
  std::array<double, 9> angular_velocity_covariance{};
  std::array<double, 3> linear_acceleration{};  // [m/s^2]
  std::array<double, 9> linear_acceleration_covariance{};
};

// sensor_msgs/Image: rows top to bottom, `step` bytes each; encoding "rgb8", "mono8", ...
struct ImageMsg {
  Header header;
  std::uint32_t height = 0;
  std::uint32_t width = 0;
  std::string encoding;
  std::uint8_t is_bigendian = 0;
  std::uint32_t step = 0;
  std::vector<std::uint8_t> data;
};

// brics_actuator/Poison.
struct PoisonMsg {
  std::string originator;
  std::string description;
  float qos = 0.0f;
};

// brics_actuator/JointValue: the unit string is checked by the youBot driver ("rad",
// "s^-1 rad", "m"); a value whose unit does not match is dropped.
struct JointValueMsg {
  double time_stamp = 0.0;  // [s]
  std::string joint_uri;
  std::string unit;
  double value = 0.0;
};

// brics_actuator/JointPositions (`positions`) and JointVelocities (`velocities`): one shape,
// two ROS types, told apart by these two structs.
struct JointPositionsMsg {
  PoisonMsg poison_stamp;
  std::vector<JointValueMsg> positions;
};
struct JointVelocitiesMsg {
  PoisonMsg poison_stamp;
  std::vector<JointValueMsg> velocities;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_ROS_MESSAGES_H_
