// roscpp's own serializer as the oracle of bridge/ros_wire.h for valid messages: every plain
// message type's sample (tests/bridge/wire_samples.h), written by hand into its ROS message and
// serialised by ros::serialization, is byte for byte what EncodeWire writes, decodes with
// DecodeWire and encodes back to the same bytes. The wire fields the plain messages do not keep
// (a header's seq, the odometry's covariances) are read past. And the data types are roscpp's.
// C++17: roscpp's headers are (bridge/ros_node.h).
#include <baxter_core_msgs/EndEffectorCommand.h>
#include <baxter_core_msgs/EndEffectorState.h>
#include <baxter_core_msgs/HeadPanCommand.h>
#include <baxter_core_msgs/JointCommand.h>
#include <brics_actuator/JointPositions.h>
#include <brics_actuator/JointVelocities.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Twist.h>
#include <gtest/gtest.h>
#include <nav_msgs/Odometry.h>
#include <ros/serialization.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/JointState.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include <cstdint>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "bridge/ros_wire.h"
#include "wire_samples.h"

namespace conchrc::bridge {
namespace {

using Bytes = std::vector<std::uint8_t>;

// The oracle's bytes.
template <typename Ros>
Bytes Serialized(const Ros& message) {
  Bytes bytes(ros::serialization::serializationLength(message));
  ros::serialization::OStream stream(bytes.data(), static_cast<std::uint32_t>(bytes.size()));
  ros::serialization::serialize(stream, message);
  return bytes;
}

// The samples as ROS messages, field by field (times > 0 through ros::Time(double)).
ros::Time RosTime(double t) { return t > 0.0 ? ros::Time(t) : ros::Time(); }
std_msgs::Header RosHeader(const Header& h) {
  std_msgs::Header r;
  r.stamp = RosTime(h.stamp);
  r.frame_id = h.frame_id;
  return r;
}
geometry_msgs::Vector3 RosVector(const std::array<double, 3>& v) {
  geometry_msgs::Vector3 r;
  r.x = v[0];
  r.y = v[1];
  r.z = v[2];
  return r;
}
geometry_msgs::Pose RosPose(const PoseMsg& p) {
  geometry_msgs::Pose r;
  r.position.x = p.position[0];
  r.position.y = p.position[1];
  r.position.z = p.position[2];
  r.orientation.w = p.orientation[0];
  r.orientation.x = p.orientation[1];
  r.orientation.y = p.orientation[2];
  r.orientation.z = p.orientation[3];
  return r;
}
geometry_msgs::Twist RosOf(const TwistMsg& m) {
  geometry_msgs::Twist r;
  r.linear = RosVector(m.linear);
  r.angular = RosVector(m.angular);
  return r;
}
rosgraph_msgs::Clock RosOf(const ClockMsg& m) {
  rosgraph_msgs::Clock r;
  r.clock = RosTime(m.clock);
  return r;
}
std_msgs::Bool RosOf(const BoolMsg& m) {
  std_msgs::Bool r;
  r.data = m.data;
  return r;
}
std_msgs::String RosOf(const StringMsg& m) {
  std_msgs::String r;
  r.data = m.data;
  return r;
}
sensor_msgs::JointState RosOf(const JointStateMsg& m) {
  sensor_msgs::JointState r;
  r.header = RosHeader(m.header);
  r.name = m.name;
  r.position = m.position;
  r.velocity = m.velocity;
  r.effort = m.effort;
  return r;
}
baxter_core_msgs::JointCommand RosOf(const JointCommandMsg& m) {
  baxter_core_msgs::JointCommand r;
  r.mode = m.mode;
  r.command = m.command;
  r.names = m.names;
  return r;
}
baxter_core_msgs::EndEffectorCommand RosOf(const EndEffectorCommandMsg& m) {
  baxter_core_msgs::EndEffectorCommand r;
  r.id = m.id;
  r.command = m.command;
  r.args = m.args;
  r.sender = m.sender;
  r.sequence = m.sequence;
  return r;
}
baxter_core_msgs::EndEffectorState RosOf(const EndEffectorStateMsg& m) {
  baxter_core_msgs::EndEffectorState r;
  r.timestamp = RosTime(m.timestamp);
  r.id = m.id;
  r.enabled = m.enabled;
  r.calibrated = m.calibrated;
  r.ready = m.ready;
  r.moving = m.moving;
  r.gripping = m.gripping;
  r.missed = m.missed;
  r.error = m.error;
  r.reverse = m.reverse;
  r.position = m.position;
  r.force = m.force;
  r.state = m.state;
  r.command = m.command;
  r.command_sender = m.command_sender;
  r.command_sequence = m.command_sequence;
  return r;
}
baxter_core_msgs::HeadPanCommand RosOf(const HeadPanCommandMsg& m) {
  baxter_core_msgs::HeadPanCommand r;
  r.target = m.target;
  r.speed_ratio = m.speed_ratio;
  r.enable_pan_request = m.enable_pan_request;
  return r;
}
nav_msgs::Odometry RosOf(const OdometryMsg& m) {
  nav_msgs::Odometry r;
  r.header = RosHeader(m.header);
  r.child_frame_id = m.child_frame_id;
  r.pose.pose = RosPose(m.pose);
  r.twist.twist = RosOf(m.twist);
  return r;
}
geometry_msgs::PoseStamped RosOf(const PoseStampedMsg& m) {
  geometry_msgs::PoseStamped r;
  r.header = RosHeader(m.header);
  r.pose = RosPose(m.pose);
  return r;
}
sensor_msgs::Imu RosOf(const ImuMsg& m) {
  sensor_msgs::Imu r;
  r.header = RosHeader(m.header);
  r.orientation.w = m.orientation[0];
  r.orientation.x = m.orientation[1];
  r.orientation.y = m.orientation[2];
  r.orientation.z = m.orientation[3];
  r.angular_velocity = RosVector(m.angular_velocity);
  r.linear_acceleration = RosVector(m.linear_acceleration);
  for (std::size_t i = 0; i < 9; ++i) {
    r.orientation_covariance[i] = m.orientation_covariance[i];
    r.angular_velocity_covariance[i] = m.angular_velocity_covariance[i];
    r.linear_acceleration_covariance[i] = m.linear_acceleration_covariance[i];
  }
  return r;
}
sensor_msgs::Image RosOf(const ImageMsg& m) {
  sensor_msgs::Image r;
  r.header = RosHeader(m.header);
  r.height = m.height;
  r.width = m.width;
  r.encoding = m.encoding;
  r.is_bigendian = m.is_bigendian;
  r.step = m.step;
  r.data = m.data;
  return r;
}
brics_actuator::Poison RosPoison(const PoisonMsg& m) {
  brics_actuator::Poison r;
  r.originator = m.originator;
  r.description = m.description;
  r.qos = m.qos;
  return r;
}
std::vector<brics_actuator::JointValue> RosValues(const std::vector<JointValueMsg>& values) {
  std::vector<brics_actuator::JointValue> r;
  for (const JointValueMsg& v : values) {
    brics_actuator::JointValue value;
    value.timeStamp = RosTime(v.time_stamp);
    value.joint_uri = v.joint_uri;
    value.unit = v.unit;
    value.value = v.value;
    r.push_back(value);
  }
  return r;
}
brics_actuator::JointPositions RosOf(const JointPositionsMsg& m) {
  brics_actuator::JointPositions r;
  r.poisonStamp = RosPoison(m.poison_stamp);
  r.positions = RosValues(m.positions);
  return r;
}
brics_actuator::JointVelocities RosOf(const JointVelocitiesMsg& m) {
  brics_actuator::JointVelocities r;
  r.poisonStamp = RosPoison(m.poison_stamp);
  r.velocities = RosValues(m.velocities);
  return r;
}

template <typename Message>
class WireOracleTest : public ::testing::Test {};
using MessageTypes = ::testing::Types<ClockMsg, BoolMsg, StringMsg, JointStateMsg, JointCommandMsg,
                                      EndEffectorCommandMsg, EndEffectorStateMsg, HeadPanCommandMsg,
                                      TwistMsg, OdometryMsg, PoseStampedMsg, ImuMsg, ImageMsg,
                                      JointPositionsMsg, JointVelocitiesMsg>;
TYPED_TEST_SUITE(WireOracleTest, MessageTypes);

TYPED_TEST(WireOracleTest, EncodesAsRoscppAndDecodesRoscppsBytes) {
  const TypeParam sample = Sample<TypeParam>();
  const auto ros = RosOf(sample);
  const Bytes oracle = Serialized(ros);
  Bytes ours;
  EncodeWire(sample, &ours);
  EXPECT_EQ(ours, oracle);
  TypeParam decoded;
  const std::optional<WireError> error = DecodeWire(oracle.data(), oracle.size(), &decoded);
  ASSERT_FALSE(error) << ToString(*error);
  Bytes again;
  EncodeWire(decoded, &again);
  EXPECT_EQ(again, oracle);
  using Ros = std::remove_const_t<decltype(ros)>;
  EXPECT_STREQ(WireDataType<TypeParam>(), ros::message_traits::DataType<Ros>::value());
}

// A header's seq and the odometry's covariances, which the plain messages do not keep, are read
// past: the rest decodes as without them.
TEST(WireOracle, FieldsNotKeptAreReadPast) {
  const OdometryMsg sample = Sample<OdometryMsg>();
  nav_msgs::Odometry ros = RosOf(sample);
  ros.header.seq = 41;
  for (std::size_t i = 0; i < 36; ++i) {
    ros.pose.covariance[i] = 1.0 + static_cast<double>(i);
    ros.twist.covariance[i] = -1.0 - static_cast<double>(i);
  }
  const Bytes full = Serialized(ros);
  OdometryMsg decoded;
  const std::optional<WireError> error = DecodeWire(full.data(), full.size(), &decoded);
  ASSERT_FALSE(error) << ToString(*error);
  Bytes again;
  EncodeWire(decoded, &again);
  EXPECT_EQ(again, Serialized(RosOf(sample)));
}

// Wall-clock stamps (1.7e9 s) as ros::Time(double) rounds them, both ways within the double's
// resolution at that size (about 240 ns).
TEST(WireOracle, WallClockStampsEncodeAsRosTimeDoes) {
  for (const double t : {1766000000.123456, 1766000000.999999999, 4294967294.5, 0.000000001}) {
    Bytes ours;
    EncodeWire(ClockMsg{t}, &ours);
    EXPECT_EQ(ours, Serialized(RosOf(ClockMsg{t}))) << t;
    ClockMsg back;
    ASSERT_FALSE(DecodeWire(ours.data(), ours.size(), &back));
    EXPECT_NEAR(back.clock, t, 1e-6) << t;
  }
}

}  // namespace
}  // namespace conchrc::bridge
