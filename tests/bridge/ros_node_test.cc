// The ROS wall (bridge/ros_node.h) over a real rosmaster: plain messages out through roscpp and
// back in, the robots' own types included, callbacks only inside Spin.
#include "bridge/ros_node.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "shared_ros.h"

namespace conchrc::bridge {
namespace {

class RosNodeTest : public ::testing::Test {
 protected:
  void SetUp() override { node_ = &conchrc::testing::Ros().node; }
  template <typename Predicate>
  bool SpinUntil(Predicate done) {
    return conchrc::testing::Ros().SpinUntil(done, 10.0);
  }
  RosNode* node_ = nullptr;
};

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

}  // namespace
}  // namespace conchrc::bridge
