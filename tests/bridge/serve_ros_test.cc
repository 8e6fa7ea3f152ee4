// `conchrc serve-ros` end to end over real ROS: the executable as a child process against the
// test binary's own rosmaster, observed and commanded by a real roscpp node (bridge/ros_node.h).
// Rates are checked on the messages' simulated-time stamps, never on wall time.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "bridge/ros_messages.h"
#include "shared_ros.h"

namespace conchrc::bridge {
namespace {

using conchrc::testing::ChildProcess;
using conchrc::testing::Ros;

constexpr double kJointStateRate = 50.0;  // Hz, the test's bridge file

class ServeRosTest : public ::testing::Test {
 protected:
  // One serve-ros for the suite (the cell takes seconds to build).
  static void SetUpTestSuite() {
    const std::filesystem::path folder = Ros().folder.path();
    const std::string bridge = (folder / "bridge.yaml").string();
    std::ofstream(bridge) << "joint_state_rate: " << kJointStateRate
                          << "\nreal_time_factor: 1.0\ncommand_timeout: 0.2\n"
                             "baxter:\n  camera_width: 64\n  camera_height: 48\n"
                             "  camera_rate: 5\n";
    server_ = new ChildProcess({CONCHRC_EXECUTABLE, "serve-ros", "--bridge", bridge},
                               (folder / "serve-ros.log").string());
  }
  static void TearDownTestSuite() {
    delete server_;  // SIGTERM, reaped (SIGKILL after 5 s)
    server_ = nullptr;
  }

  // The latest joint state of `joint` in /robot/joint_states, with its stamp.
  struct Sample {
    double stamp = -1.0, position = 0.0, velocity = 0.0;
  };
  void WatchJointStates() {
    subscription_ = Ros().node.Subscribe<JointStateMsg>(
        "/robot/joint_states", 100, [this](const JointStateMsg& m) {
          stamps_.push_back(m.header.stamp);
          for (std::size_t i = 0; i < m.name.size(); ++i) {
            latest_[m.name[i]] = {m.header.stamp, m.position[i], m.velocity[i]};
          }
        });
    ASSERT_TRUE(Ros().SpinUntil([&] { return stamps_.size() >= 3 || !server_->running(); }))
        << "no joint states from serve-ros (see " << (Ros().folder.path() / "serve-ros.log") << ")";
    ASSERT_TRUE(server_->running()) << "serve-ros ended early; see its log";
  }

  // Sends a velocity command for one left-arm joint at 50 Hz of wall time for `seconds` of
  // simulated time (the stamps of the joint states say how far the twin went).
  void CommandLeft(const std::string& joint, double velocity, double seconds) {
    Publisher<JointCommandMsg>& out = LeftCommand();
    const double start = latest_[joint].stamp;
    for (int i = 0; i < 100000 && latest_[joint].stamp < start + seconds; ++i) {
      JointCommandMsg command;
      command.mode = JointCommandMsg::kVelocityMode;
      command.names = {joint};
      command.command = {velocity};
      out.Publish(command);
      Ros().node.SpinFor(0.02);
      if (!server_->running()) break;
      max_speed_ = std::max(max_speed_, std::abs(latest_[joint].velocity));
    }
  }

  Publisher<JointCommandMsg>& LeftCommand() {
    if (left_.topic().empty()) {
      left_ = Ros().node.Advertise<JointCommandMsg>("/robot/limb/left/joint_command");
    }
    Ros().SpinUntil([&] { return left_.subscribers() > 0; });
    return left_;
  }

  static ChildProcess* server_;
  Publisher<JointCommandMsg> left_;
  Subscription subscription_;
  std::vector<double> stamps_;
  std::map<std::string, Sample> latest_;
  double max_speed_ = 0.0;
};
ChildProcess* ServeRosTest::server_ = nullptr;

TEST_F(ServeRosTest, JointStatesArriveAtTheConfiguredRateOnSimulatedTime) {
  WatchJointStates();
  ASSERT_TRUE(Ros().SpinUntil([&] { return stamps_.size() >= 60; }));
  // consecutive stamps 1 / rate apart (to the 2 ms physics step), none missing or repeated
  for (std::size_t i = 1; i < stamps_.size(); ++i) {
    EXPECT_NEAR(stamps_[i] - stamps_[i - 1], 1.0 / kJointStateRate, 0.0021) << "at " << i;
  }
  // every Baxter joint of the bridge file, by the robot's names
  for (const char* joint : {"left_s0", "left_w2", "right_e1", "head_pan",
                            "left_gripper_l_finger_joint", "right_gripper_r_finger_joint"}) {
    EXPECT_TRUE(latest_.count(joint)) << joint;
  }
  bool sim_time = false;
  EXPECT_TRUE(Ros().node.GetParam("/use_sim_time", &sim_time));
  EXPECT_TRUE(sim_time);
}

TEST_F(ServeRosTest, AVelocityCommandMovesTheJointThatWayWithinTheLimitAndStaleOnesStop) {
  WatchJointStates();
  const double before = latest_["left_s0"].position;
  CommandLeft("left_s0", 0.3, 0.5);
  const double after_positive = latest_["left_s0"].position;
  EXPECT_GT(after_positive - before, 0.05);  // 0.3 rad/s for 0.5 s: 0.15 rad, less the ramp
  // far above the paper's 0.6 rad/s: clamped (the mean speed once the reversal has settled;
  // the servo overshoots briefly when the arm reverses)
  CommandLeft("left_s0", -5.0, 0.4);
  const Sample settled = latest_["left_s0"];
  CommandLeft("left_s0", -5.0, 0.4);
  const Sample end = latest_["left_s0"];
  const double speed = (settled.position - end.position) / (end.stamp - settled.stamp);
  EXPECT_LT(end.position, after_positive - 0.1);
  EXPECT_LE(speed, 0.6 * 1.03);
  EXPECT_GT(speed, 0.5);
  // no more commands: after the 0.2 s timeout the joint stops and holds
  const double stop_stamp = latest_["left_s0"].stamp;
  ASSERT_TRUE(Ros().SpinUntil([&] { return latest_["left_s0"].stamp > stop_stamp + 0.8; }));
  const double held = latest_["left_s0"].position;
  EXPECT_LT(std::abs(latest_["left_s0"].velocity), 0.02);
  const double held_stamp = latest_["left_s0"].stamp;
  ASSERT_TRUE(Ros().SpinUntil([&] { return latest_["left_s0"].stamp > held_stamp + 0.5; }));
  EXPECT_NEAR(latest_["left_s0"].position, held, 0.01);
}

TEST_F(ServeRosTest, MalformedCommandsMoveNothing) {
  WatchJointStates();
  Publisher<JointCommandMsg>& out = LeftCommand();
  const double before = latest_["left_e1"].position;
  const double start = latest_["left_e1"].stamp;
  for (int i = 0; i < 100000 && latest_["left_e1"].stamp < start + 0.5; ++i) {
    JointCommandMsg nan_command{JointCommandMsg::kVelocityMode, {std::nan("")}, {"left_e1"}};
    JointCommandMsg other_limb{JointCommandMsg::kVelocityMode, {0.5}, {"right_e1"}};
    JointCommandMsg lengths{JointCommandMsg::kVelocityMode, {0.5, 0.5}, {"left_e1"}};
    JointCommandMsg torque{JointCommandMsg::kTorqueMode, {0.5}, {"left_e1"}};
    for (const JointCommandMsg& bad : {nan_command, other_limb, lengths, torque}) out.Publish(bad);
    Ros().node.SpinFor(0.02);
  }
  EXPECT_NEAR(latest_["left_e1"].position, before, 0.005);
}

TEST_F(ServeRosTest, CmdVelDrivesTheYoubotAndOdometryFollows) {
  std::vector<OdometryMsg> odometry;
  Subscription odom = Ros().node.Subscribe<OdometryMsg>(
      "odom", 100, [&](const OdometryMsg& m) { odometry.push_back(m); });
  ASSERT_TRUE(Ros().SpinUntil([&] { return !odometry.empty() || !server_->running(); }));
  Publisher<TwistMsg> cmd_vel = Ros().node.Advertise<TwistMsg>("cmd_vel");
  ASSERT_TRUE(Ros().SpinUntil([&] { return cmd_vel.subscribers() > 0; }));
  const OdometryMsg start = odometry.back();
  for (int i = 0; i < 100000 && odometry.back().header.stamp < start.header.stamp + 1.0; ++i) {
    TwistMsg twist;
    twist.linear = {0.2, 0.0, 0.0};  // forward
    cmd_vel.Publish(twist);
    Ros().node.SpinFor(0.02);
  }
  const OdometryMsg& end = odometry.back();
  EXPECT_GT(end.pose.position[0] - start.pose.position[0], 0.05);
  EXPECT_NEAR(end.pose.position[1] - start.pose.position[1], 0.0, 0.02);
  EXPECT_EQ(end.header.frame_id, "odom");
  EXPECT_EQ(end.child_frame_id, "base_footprint");
}

TEST_F(ServeRosTest, ClockCameraMotionCaptureAndWatchArePublished) {
  std::vector<double> clock;
  std::vector<ImageMsg> images;
  std::vector<PoseStampedMsg> poses;
  std::vector<ImuMsg> imu;
  Subscription s1 = Ros().node.Subscribe<ClockMsg>(
      "/clock", 100, [&](const ClockMsg& m) { clock.push_back(m.clock); });
  Subscription s2 = Ros().node.Subscribe<ImageMsg>("/cameras/head_camera/image", 2,
                                                   [&](const ImageMsg& m) { images.push_back(m); });
  Subscription s3 = Ros().node.Subscribe<PoseStampedMsg>(
      "/vrpn_client_node/object_0/pose", 100, [&](const PoseStampedMsg& m) { poses.push_back(m); });
  Subscription s4 =
      Ros().node.Subscribe<ImuMsg>("/watch/imu", 100, [&](const ImuMsg& m) { imu.push_back(m); });
  ASSERT_TRUE(Ros().SpinUntil([&] {
    return (clock.size() > 10 && !images.empty() && !poses.empty() && imu.size() > 3) ||
           !server_->running();
  }));
  EXPECT_TRUE(std::is_sorted(clock.begin(), clock.end()));
  EXPECT_EQ(images[0].width, 64u);
  EXPECT_EQ(images[0].height, 48u);
  EXPECT_EQ(images[0].encoding, "rgb8");
  EXPECT_EQ(images[0].data.size(), 64u * 48u * 3u);
  EXPECT_EQ(poses[0].header.frame_id, "world");
  EXPECT_GT(poses[0].pose.position[2], 0.0);  // an object on the warehouse floor or shelf
  // the standing operator's watch: gravity, |a| about 9.8 m/s^2
  const auto& a = imu.back().linear_acceleration;
  EXPECT_NEAR(std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]), 9.81, 1.0);
  EXPECT_EQ(imu.back().header.frame_id, "watch");
}

TEST_F(ServeRosTest, DisabledBaxterRefusesCommandsUntilEnabledAgain) {
  WatchJointStates();
  Publisher<BoolMsg> enable = Ros().node.Advertise<BoolMsg>("/robot/set_super_enable", 1, true);
  ASSERT_TRUE(Ros().SpinUntil([&] { return enable.subscribers() > 0; }));
  enable.Publish({false});
  Ros().node.SpinFor(0.2);
  const double before = latest_["left_w0"].position;
  CommandLeft("left_w0", 0.4, 0.4);
  EXPECT_NEAR(latest_["left_w0"].position, before, 0.005);  // disabled: nothing moves
  enable.Publish({true});
  Ros().node.SpinFor(0.2);
  CommandLeft("left_w0", 0.4, 0.4);
  EXPECT_GT(latest_["left_w0"].position - before, 0.05);
}

// Bad input exits 2 naming the file, line and key, before any ROS (no master needed).
TEST(ServeRosInputTest, BadBridgeFilesExitTwoNamingFileLineAndKey) {
  conchrc::testing::TempFolder folder;
  const std::string bad_limit = (folder / "limit.yaml").string();
  const std::string bad_joint = (folder / "joint.yaml").string();
  std::ofstream(bad_limit) << "limits:\n  arm_joint_velocity: -1\n";
  std::ofstream(bad_joint) << "baxter:\n  joints:\n    left_s0: left_s0\n    left_elbow: e\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {bad_limit, bad_limit + ":2: limits.arm_joint_velocity: expected a number in (0, 10]"},
      {bad_joint, bad_joint + ":4: baxter.joints.left_elbow: not a joint of the twin's baxter"},
  };
  for (const auto& [file, message] : cases) {
    const std::string log = (folder / "log.txt").string();
    ChildProcess child({CONCHRC_EXECUTABLE, "serve-ros", "--bridge", file, "--no-camera"}, log);
    for (int i = 0; i < 6000 && child.running(); ++i) ::usleep(10000);
    const int status = child.Stop();
    ASSERT_TRUE(WIFEXITED(status)) << file;
    EXPECT_EQ(WEXITSTATUS(status), 2) << conchrc::testing::ReadFile(log);
    EXPECT_NE(conchrc::testing::ReadFile(log).find(message), std::string::npos)
        << conchrc::testing::ReadFile(log);
  }
}

}  // namespace
}  // namespace conchrc::bridge
