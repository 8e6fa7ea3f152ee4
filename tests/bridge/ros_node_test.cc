// The ROS wall (bridge/ros_node.h) over a real rosmaster: plain messages out through roscpp and
// back in, the robots' own types included, every message type field for field, callbacks only
// inside Spin, malformed frames from another node dropped and counted.
#include "bridge/ros_node.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <string>
#include <vector>

#include "bridge/ros_wire.h"
#include "ros_test_env.h"
#include "shared_ros.h"
#include "wire_samples.h"

namespace conchrc::bridge {
namespace {

class RosNodeTest : public ::testing::Test {
 protected:
  void SetUp() override { node_ = &conchrc::testing::Ros().node; }
  template <typename Predicate>
  bool SpinUntil(Predicate done) {
    return conchrc::testing::Ros().SpinUntil(done, 10.0);
  }
  // `message` published on `topic` and received back through roscpp: every field out by the
  // message's encoder and in by its bounded decoder (bridge/ros_wire.h).
  template <typename Message>
  Message RoundTrip(const std::string& topic, const Message& message) {
    std::vector<Message> received;
    Subscription subscription =
        node_->Subscribe<Message>(topic, 10, [&](const Message& in) { received.push_back(in); });
    Publisher<Message> publisher = node_->Advertise<Message>(topic);
    EXPECT_TRUE(SpinUntil([&] { return publisher.subscribers() > 0; })) << topic;
    publisher.Publish(message);
    EXPECT_TRUE(SpinUntil([&] { return !received.empty(); })) << topic;
    return received.empty() ? Message{} : received[0];
  }
  RosNode* node_ = nullptr;
};

// Every plain message type, each field set to a value other than its default, comes back equal:
// the one field list per message (bridge/ros_wire.cc) serves both ways.
TEST_F(RosNodeTest, EveryMessageTypeRoundTripsEveryField) {
  EXPECT_DOUBLE_EQ(RoundTrip("/rt/clock", ClockMsg{4.5}).clock, 4.5);
  EXPECT_TRUE(RoundTrip("/rt/bool", BoolMsg{true}).data);
  EXPECT_EQ(RoundTrip("/rt/string", StringMsg{"{\"a\": 1}"}).data, "{\"a\": 1}");

  JointStateMsg state;
  state.header = {7.25, "base"};
  state.name = {"a", "b"};
  state.position = {0.5, -1.0};
  state.velocity = {0.25, 2.0};
  state.effort = {3.0, -4.0};
  const JointStateMsg state_back = RoundTrip("/rt/joint_state", state);
  EXPECT_DOUBLE_EQ(state_back.header.stamp, 7.25);
  EXPECT_EQ(state_back.header.frame_id, "base");
  EXPECT_EQ(state_back.name, state.name);
  EXPECT_EQ(state_back.position, state.position);
  EXPECT_EQ(state_back.velocity, state.velocity);
  EXPECT_EQ(state_back.effort, state.effort);

  const EndEffectorCommandMsg command{65664, "go", "{\"position\": 40}", "conchrc", 17};
  const EndEffectorCommandMsg command_back = RoundTrip("/rt/ee_command", command);
  EXPECT_EQ(command_back.id, 65664u);
  EXPECT_EQ(command_back.command, "go");
  EXPECT_EQ(command_back.args, command.args);
  EXPECT_EQ(command_back.sender, "conchrc");
  EXPECT_EQ(command_back.sequence, 17u);

  EndEffectorStateMsg gripper;
  gripper.timestamp = 3.5;
  gripper.id = 65664;
  gripper.enabled = 1;
  gripper.calibrated = 1;
  gripper.ready = 1;
  gripper.moving = 2;
  gripper.gripping = 1;
  gripper.missed = 2;
  gripper.error = 1;
  gripper.reverse = 2;
  gripper.position = 42.5f;
  gripper.force = 12.5f;
  gripper.state = "{}";
  gripper.command = "grip";
  gripper.command_sender = "bridge";
  gripper.command_sequence = 9;
  const EndEffectorStateMsg gripper_back = RoundTrip("/rt/ee_state", gripper);
  EXPECT_DOUBLE_EQ(gripper_back.timestamp, 3.5);
  EXPECT_EQ(gripper_back.id, 65664u);
  const std::vector<int> flags = {
      gripper_back.enabled,  gripper_back.calibrated, gripper_back.ready, gripper_back.moving,
      gripper_back.gripping, gripper_back.missed,     gripper_back.error, gripper_back.reverse};
  EXPECT_EQ(flags, (std::vector<int>{1, 1, 1, 2, 1, 2, 1, 2}));
  EXPECT_FLOAT_EQ(gripper_back.position, 42.5f);
  EXPECT_FLOAT_EQ(gripper_back.force, 12.5f);
  EXPECT_EQ(gripper_back.state, "{}");
  EXPECT_EQ(gripper_back.command, "grip");
  EXPECT_EQ(gripper_back.command_sender, "bridge");
  EXPECT_EQ(gripper_back.command_sequence, 9u);

  const HeadPanCommandMsg pan_back = RoundTrip("/rt/head_pan", HeadPanCommandMsg{0.75f, 0.5f, 1});
  EXPECT_FLOAT_EQ(pan_back.target, 0.75f);
  EXPECT_FLOAT_EQ(pan_back.speed_ratio, 0.5f);
  EXPECT_EQ(pan_back.enable_pan_request, 1);

  const TwistMsg twist{{0.1, 0.2, 0.3}, {-0.4, -0.5, -0.6}};
  const TwistMsg twist_back = RoundTrip("/rt/twist", twist);
  EXPECT_EQ(twist_back.linear, twist.linear);
  EXPECT_EQ(twist_back.angular, twist.angular);

  // quaternions stay (w, x, y, z)
  const PoseMsg pose{{1.0, 2.0, 3.0}, {0.5, 0.5, -0.5, 0.5}};
  OdometryMsg odometry;
  odometry.header = {8.0, "odom"};
  odometry.child_frame_id = "base_footprint";
  odometry.pose = pose;
  odometry.twist = twist;
  const OdometryMsg odometry_back = RoundTrip("/rt/odometry", odometry);
  EXPECT_DOUBLE_EQ(odometry_back.header.stamp, 8.0);
  EXPECT_EQ(odometry_back.header.frame_id, "odom");
  EXPECT_EQ(odometry_back.child_frame_id, "base_footprint");
  EXPECT_EQ(odometry_back.pose.position, pose.position);
  EXPECT_EQ(odometry_back.pose.orientation, pose.orientation);
  EXPECT_EQ(odometry_back.twist.linear, twist.linear);
  EXPECT_EQ(odometry_back.twist.angular, twist.angular);

  const PoseStampedMsg body_back = RoundTrip("/rt/pose", PoseStampedMsg{{9.5, "world"}, pose});
  EXPECT_DOUBLE_EQ(body_back.header.stamp, 9.5);
  EXPECT_EQ(body_back.header.frame_id, "world");
  EXPECT_EQ(body_back.pose.position, pose.position);
  EXPECT_EQ(body_back.pose.orientation, pose.orientation);

  const ImuMsg imu = Sample<ImuMsg>();  // stamp 10.5, frame "watch"
  const ImuMsg imu_back = RoundTrip("/rt/imu", imu);
  EXPECT_DOUBLE_EQ(imu_back.header.stamp, 10.5);
  EXPECT_EQ(imu_back.orientation, imu.orientation);
  EXPECT_EQ(imu_back.angular_velocity, imu.angular_velocity);
  EXPECT_EQ(imu_back.linear_acceleration, imu.linear_acceleration);
  EXPECT_EQ(imu_back.orientation_covariance, imu.orientation_covariance);
  EXPECT_EQ(imu_back.angular_velocity_covariance, imu.angular_velocity_covariance);
  EXPECT_EQ(imu_back.linear_acceleration_covariance, imu.linear_acceleration_covariance);

  ImageMsg image;
  image.header = {11.0, "head_camera"};
  image.height = 1;
  image.width = 2;
  image.encoding = "mono8";
  image.is_bigendian = 1;
  image.step = 2;
  image.data = {3, 250};
  const ImageMsg image_back = RoundTrip("/rt/image", image);
  EXPECT_EQ(image_back.height, 1u);
  EXPECT_EQ(image_back.width, 2u);
  EXPECT_EQ(image_back.encoding, "mono8");
  EXPECT_EQ(image_back.is_bigendian, 1);
  EXPECT_EQ(image_back.step, 2u);
  EXPECT_EQ(image_back.data, image.data);

  JointPositionsMsg positions;
  positions.poison_stamp = {"conchrc", "none", 0.5f};
  positions.positions = {{1.25, "arm_joint_1", "rad", 2.5}, {0.0, "arm_joint_2", "rad", -1.0}};
  const JointPositionsMsg positions_back = RoundTrip("/rt/positions", positions);
  EXPECT_EQ(positions_back.poison_stamp.originator, "conchrc");
  EXPECT_EQ(positions_back.poison_stamp.description, "none");
  EXPECT_FLOAT_EQ(positions_back.poison_stamp.qos, 0.5f);
  ASSERT_EQ(positions_back.positions.size(), 2u);
  EXPECT_DOUBLE_EQ(positions_back.positions[0].time_stamp, 1.25);
  EXPECT_EQ(positions_back.positions[0].joint_uri, "arm_joint_1");
  EXPECT_EQ(positions_back.positions[0].unit, "rad");
  EXPECT_DOUBLE_EQ(positions_back.positions[0].value, 2.5);
  EXPECT_DOUBLE_EQ(positions_back.positions[1].time_stamp, 0.0);  // unset stays unset
  EXPECT_DOUBLE_EQ(positions_back.positions[1].value, -1.0);

  JointVelocitiesMsg velocities;
  velocities.poison_stamp = {"bridge", "", 1.0f};
  velocities.velocities = {{2.0, "gripper", "m", 0.01}};
  const JointVelocitiesMsg velocities_back = RoundTrip("/rt/velocities", velocities);
  EXPECT_EQ(velocities_back.poison_stamp.originator, "bridge");
  ASSERT_EQ(velocities_back.velocities.size(), 1u);
  EXPECT_DOUBLE_EQ(velocities_back.velocities[0].time_stamp, 2.0);
  EXPECT_EQ(velocities_back.velocities[0].joint_uri, "gripper");
  EXPECT_EQ(velocities_back.velocities[0].unit, "m");
  EXPECT_DOUBLE_EQ(velocities_back.velocities[0].value, 0.01);
  // a negative time is sent as unset (ros::Time refuses negative times)
  EXPECT_DOUBLE_EQ(RoundTrip("/rt/clock_negative", ClockMsg{-1.0}).clock, 0.0);
}

TEST_F(RosNodeTest, JointCommandsGoThroughRoscppAndBack) {
  std::vector<JointCommandMsg> received;
  Subscription subscription = node_->Subscribe<JointCommandMsg>(
      "/robot/limb/left/joint_command", 10,
      [&](const JointCommandMsg& message) { received.push_back(message); });
  Publisher<JointCommandMsg> publisher =
      node_->Advertise<JointCommandMsg>("/robot/limb/left/joint_command");
  ASSERT_TRUE(SpinUntil([&] { return publisher.subscribers() > 0; }));
  JointCommandMsg command;
  command.mode = JointCommandMsg::kVelocityMode;
  command.names = {"left_s0", "left_e1"};
  command.command = {0.1, -0.2};
  publisher.Publish(command);
  ASSERT_TRUE(SpinUntil([&] { return !received.empty(); }));
  EXPECT_EQ(received[0].mode, 2);
  EXPECT_EQ(received[0].names, command.names);
  EXPECT_EQ(received[0].command, command.command);
  EXPECT_EQ(publisher.topic(), "/robot/limb/left/joint_command");
}

TEST_F(RosNodeTest, CallbacksRunOnlyInsideSpin) {
  int count = 0;
  Subscription subscription = node_->Subscribe<JointVelocitiesMsg>(
      "arm_1/arm_controller/velocity_command", 10, [&](const JointVelocitiesMsg& message) {
        ASSERT_EQ(message.velocities.size(), 1u);
        EXPECT_EQ(message.velocities[0].unit, "s^-1 rad");
        ++count;
      });
  Publisher<JointVelocitiesMsg> publisher =
      node_->Advertise<JointVelocitiesMsg>("arm_1/arm_controller/velocity_command");
  ASSERT_TRUE(SpinUntil([&] { return publisher.subscribers() > 0; }));
  JointVelocitiesMsg message;
  message.velocities.push_back({1.5, "arm_joint_1", "s^-1 rad", 0.3});
  publisher.Publish(message);
  // delivered to the queue by roscpp's threads, but not handled until Spin
  ::usleep(300000);
  EXPECT_EQ(count, 0);
  ASSERT_TRUE(SpinUntil([&] { return count == 1; }));
  // a relative name resolves in the node's (root) namespace
  EXPECT_EQ(node_->Resolve("arm_1/arm_controller/velocity_command"),
            "/arm_1/arm_controller/velocity_command");
}

TEST_F(RosNodeTest, ImagesAndParameters) {
  std::vector<ImageMsg> images;
  Subscription subscription = node_->Subscribe<ImageMsg>(
      "/cameras/head_camera/image", 2, [&](const ImageMsg& image) { images.push_back(image); });
  Publisher<ImageMsg> publisher = node_->Advertise<ImageMsg>("/cameras/head_camera/image", 2);
  ASSERT_TRUE(SpinUntil([&] { return publisher.subscribers() > 0; }));
  ImageMsg image;
  image.header = {12.25, "head_camera"};
  image.width = 4;
  image.height = 2;
  image.encoding = "rgb8";
  image.step = 12;
  image.data.assign(24, 7);
  publisher.Publish(image);
  ASSERT_TRUE(SpinUntil([&] { return !images.empty(); }));
  EXPECT_DOUBLE_EQ(images[0].header.stamp, 12.25);
  EXPECT_EQ(images[0].header.frame_id, "head_camera");
  EXPECT_EQ(images[0].data, image.data);
  node_->SetParam("/use_sim_time", true);
  bool sim_time = false;
  EXPECT_TRUE(node_->GetParam("/use_sim_time", &sim_time));
  EXPECT_TRUE(sim_time);
  EXPECT_TRUE(node_->MasterReachable());
}

std::string Hex(const std::vector<std::uint8_t>& bytes) {
  std::string hex;
  char digits[3];
  for (const std::uint8_t byte : bytes) {
    std::snprintf(digits, sizeof digits, "%02x", byte);
    hex += digits;
  }
  return hex;
}

// Frames from another node on the master that are not messages of their type (the 266-byte
// JointState the wire fuzz target found, which had roscpp allocate 13.7 GB; a message cut short;
// one with a byte more) never reach the callback: each is dropped and counted, the last one's
// error names the topic, type and field, and the valid message sent among them gets through.
TEST_F(RosNodeTest, MalformedFramesFromAPeerAreDroppedAndCounted) {
  const std::string topic = "/malformed/joint_states";
  std::vector<JointStateMsg> received;
  Subscription subscription = node_->Subscribe<JointStateMsg>(
      topic, 10, [&](const JointStateMsg& m) { received.push_back(m); });
  const long long malformed_before = node_->malformed();

  std::ifstream seed(std::filesystem::path(CONCHRC_TEST_DATA_DIR) /
                         "../../fuzz/corpus/ros_wire/youbot_position_13gb",
                     std::ios::binary);
  ASSERT_TRUE(seed);
  std::vector<std::uint8_t> finding((std::istreambuf_iterator<char>(seed)),
                                    std::istreambuf_iterator<char>());
  finding.erase(finding.begin());  // byte 0: the fuzz target's topic
  JointStateMsg valid;
  valid.header = {5.0, "base"};
  valid.name = {"arm_joint_1"};
  valid.position = {0.25};
  std::vector<std::uint8_t> good, cut, longer;
  EncodeWire(valid, &good);
  cut.assign(good.begin(), good.end() - 3);
  longer = good;
  longer.push_back(0);

  conchrc::testing::ChildProcess peer(
      {"/usr/bin/python3", CONCHRC_RAW_PUBLISHER, topic, "sensor_msgs/JointState",
       // sensor_msgs/JointState's MD5 (roscpp checks it on connection)
       "3066dcd76a6cfaef579bd0f34173e9fd", Hex(finding), Hex(cut), Hex(good), Hex(longer)});
  ASSERT_TRUE(conchrc::testing::Ros().SpinUntil(
      [&] { return subscription.malformed() == 3 && received.size() == 1; }, 60.0))
      << subscription.malformed() << " malformed, " << received.size() << " received";
  EXPECT_EQ(received[0].name, valid.name);
  EXPECT_EQ(received[0].position, valid.position);
  EXPECT_EQ(node_->malformed() - malformed_before, 3);
  const std::optional<WireError> last = subscription.last_malformed();
  ASSERT_TRUE(last);
  EXPECT_EQ(last->topic, topic);
  EXPECT_EQ(last->type, "sensor_msgs/JointState");
  EXPECT_EQ(last->fault, WireFault::kTrailingBytes);
  EXPECT_NE(ToString(*last).find("sensor_msgs/JointState on /malformed/joint_states"),
            std::string::npos)
      << ToString(*last);
}

}  // namespace
}  // namespace conchrc::bridge
