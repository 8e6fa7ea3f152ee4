// One plain message of every type of bridge/ros_messages.h, every field away from its default:
// what the wire tests encode, cut and compare with roscpp (tests/bridge/ros_wire_test.cc,
// ros_wire_oracle_test.cc). Valid C++17 (the oracle test includes roscpp) and C++20.
#ifndef CONCHRC_TESTS_BRIDGE_WIRE_SAMPLES_H_
#define CONCHRC_TESTS_BRIDGE_WIRE_SAMPLES_H_

#include <cstddef>

#include "bridge/ros_messages.h"

namespace conchrc::bridge {

// One message of each type, every field away from its default.
template <typename Message>
Message Sample();
template <>
inline ClockMsg Sample() {
  return {4.5};
}
template <>
inline BoolMsg Sample() {
  return {true};
}
template <>
inline StringMsg Sample() {
  return {"{\"a\": 1}"};
}
template <>
inline JointStateMsg Sample() {
  return {{7.25, "base"}, {"a", "bb"}, {0.5, -1.0}, {0.25, 2.0}, {3.0, -4.0}};
}
template <>
inline JointCommandMsg Sample() {
  return {JointCommandMsg::kVelocityMode, {0.1, -0.2}, {"left_s0", "left_s1"}};
}
template <>
inline EndEffectorCommandMsg Sample() {
  return {65664, "go", "{\"position\": 40}", "conchrc", 17};
}
template <>
inline EndEffectorStateMsg Sample() {
  return {3.5, 65664, 1, 1, 1, 2, 1, 2, 1, 2, 42.5f, 12.5f, "{}", "grip", "bridge", 9};
}
template <>
inline HeadPanCommandMsg Sample() {
  return {0.75f, 0.5f, 1};
}
template <>
inline TwistMsg Sample() {
  return {{0.1, 0.2, 0.3}, {-0.4, -0.5, -0.6}};
}
template <>
inline OdometryMsg Sample() {
  return {{8.0, "odom"},
          "base_footprint",
          {{1.0, 2.0, 3.0}, {0.5, 0.5, -0.5, 0.5}},
          Sample<TwistMsg>()};
}
template <>
inline PoseStampedMsg Sample() {
  return {{9.5, "world"}, {{1.0, 2.0, 3.0}, {0.5, 0.5, -0.5, 0.5}}};
}
template <>
inline ImuMsg Sample() {
  ImuMsg imu;
  imu.header = {10.5, "watch"};
  imu.orientation = {0.0, 1.0, 0.0, 0.0};
  imu.angular_velocity = {0.1, 0.2, 0.3};
  imu.linear_acceleration = {0.0, 0.0, 9.81};
  for (std::size_t i = 0; i < 9; ++i) {
    imu.orientation_covariance[i] = 1.0 + static_cast<double>(i);
    imu.angular_velocity_covariance[i] = 10.0 + static_cast<double>(i);
    imu.linear_acceleration_covariance[i] = 100.0 + static_cast<double>(i);
  }
  return imu;
}
template <>
inline ImageMsg Sample() {
  return {{11.0, "head_camera"}, 1, 2, "mono8", 1, 2, {3, 250}};
}
template <>
inline JointPositionsMsg Sample() {
  return {{"conchrc", "none", 0.5f},
          {{1.25, "arm_joint_1", "rad", 2.5}, {0.0, "arm_joint_2", "rad", -1.0}}};
}
template <>
inline JointVelocitiesMsg Sample() {
  return {{"bridge", "", 1.0f}, {{2.0, "gripper", "m", 0.01}}};
}

}  // namespace conchrc::bridge

#endif  // CONCHRC_TESTS_BRIDGE_WIRE_SAMPLES_H_
