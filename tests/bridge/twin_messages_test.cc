// The twin's state as ROS messages: odometry from the start pose with the twist in the base
// frame, joint states by the robot's names, world poses, rgb8 images, the watch in m/s^2.
#include "bridge/twin_messages.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/control/test_models.h"
#include "twin/mujoco_handles.h"

namespace conchrc::bridge {
namespace {

class TwinMessagesTest : public ::testing::Test {
 protected:
  TwinMessagesTest()
      : model_(twin::LoadModelFromString(control::testing::kBaseMjcf)),
        data_(twin::MakeData(*model_)) {
    const int x = mj_name2id(model_.get(), mjOBJ_JOINT, "base_x");
    const int y = mj_name2id(model_.get(), mjOBJ_JOINT, "base_y");
    const int t = mj_name2id(model_.get(), mjOBJ_JOINT, "base_theta");
    base_ = {model_->jnt_qposadr[x], model_->jnt_qposadr[y], model_->jnt_qposadr[t],
             model_->jnt_dofadr[x],  model_->jnt_dofadr[y],  model_->jnt_dofadr[t]};
  }
  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
  PlanarBase base_;
};

TEST_F(TwinMessagesTest, OdometryStartsAtTheStartPoseWithTheTwistInTheBaseFrame) {
  const double pi = std::acos(-1.0);
  // started at (1, 2) facing +y; now 0.5 m further along +y, turned a further 90 deg, moving
  // along -x of the placement frame (forward for a base facing -x)
  data_->qpos[base_.x_qpos] = 1.0;
  data_->qpos[base_.y_qpos] = 2.5;
  data_->qpos[base_.theta_qpos] = pi;
  data_->qvel[base_.x_dof] = -0.3;
  data_->qvel[base_.theta_dof] = 0.1;
  const OdometryMsg odom =
      BaseOdometry(*data_, base_, {1.0, 2.0, pi / 2}, "odom", "base_footprint", 3.5);
  EXPECT_NEAR(odom.pose.position[0], 0.5, 1e-12);  // straight ahead of the start pose
  EXPECT_NEAR(odom.pose.position[1], 0.0, 1e-12);
  EXPECT_NEAR(odom.pose.orientation[0], std::cos(pi / 4), 1e-12);  // yaw +90 deg
  EXPECT_NEAR(odom.pose.orientation[3], std::sin(pi / 4), 1e-12);
  EXPECT_NEAR(odom.twist.linear[0], 0.3, 1e-12);  // forward
  EXPECT_NEAR(odom.twist.linear[1], 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(odom.twist.angular[2], 0.1);
  EXPECT_EQ(odom.header.frame_id, "odom");
  EXPECT_EQ(odom.child_frame_id, "base_footprint");
  EXPECT_DOUBLE_EQ(odom.header.stamp, 3.5);
}

TEST_F(TwinMessagesTest, JointStatesAndPosesReadTheData) {
  data_->qpos[base_.y_qpos] = -0.25;
  data_->qvel[base_.y_dof] = 0.125;
  mj_forward(model_.get(), data_.get());
  const JointStateMsg states = JointStates(*data_, {{"lateral", base_.y_qpos, base_.y_dof}}, 2.0);
  ASSERT_EQ(states.name.size(), 1u);
  EXPECT_EQ(states.name[0], "lateral");
  EXPECT_DOUBLE_EQ(states.position[0], -0.25);
  EXPECT_DOUBLE_EQ(states.velocity[0], 0.125);
  const int body = mj_name2id(model_.get(), mjOBJ_BODY, "base_link");
  const PoseStampedMsg pose = BodyPose(*data_, body, "world", 2.0);
  EXPECT_NEAR(pose.pose.position[1], -0.25, 1e-12);
  EXPECT_NEAR(pose.pose.position[2], 0.084, 1e-12);
  EXPECT_NEAR(pose.pose.orientation[0], 1.0, 1e-12);
}

TEST(TwinMessagesImageTest, BgrBecomesRgb8RowsTopToBottom) {
  cv::Mat bgr(2, 3, CV_8UC3, cv::Scalar(0, 0, 0));
  bgr.at<cv::Vec3b>(0, 0) = {255, 0, 0};  // blue, top left
  bgr.at<cv::Vec3b>(1, 2) = {0, 0, 200};  // red, bottom right
  const ImageMsg image = RgbImage(bgr, "head_camera", 1.0);
  EXPECT_EQ(image.width, 3u);
  EXPECT_EQ(image.height, 2u);
  EXPECT_EQ(image.step, 9u);
  ASSERT_EQ(image.data.size(), 18u);
  EXPECT_EQ(image.data[2], 255);  // top left: R 0, G 0, B 255
  EXPECT_EQ(image.data[0], 0);
  EXPECT_EQ(image.data[15], 200);  // bottom right: R 200
  EXPECT_THROW(RgbImage(cv::Mat(2, 2, CV_8UC1), "x", 0.0), std::invalid_argument);
}

TEST(TwinMessagesImuTest, TheWatchInMetresPerSecondSquared) {
  perception::ImuSample sample;
  sample.time_s = 0.5;
  sample.accel_g = {0.0, 0.0, 1.0};
  const ImuMsg imu = WatchImu(sample, "watch");
  EXPECT_DOUBLE_EQ(imu.linear_acceleration[2], 9.80665);
  EXPECT_EQ(imu.orientation_covariance[0], -1.0);
  EXPECT_EQ(imu.angular_velocity_covariance[0], -1.0);  // no gyro in this sample
  sample.gyro_rad_s = Eigen::Vector3d(0.1, 0.0, 0.0);
  EXPECT_DOUBLE_EQ(WatchImu(sample, "watch").angular_velocity[0], 0.1);
}

}  // namespace
}  // namespace conchrc::bridge
