// The real robots' transport (bridge/ros_hardware.h) over a real rosmaster: the test plays the
// robots (publishes their state topics, subscribes their command topics); the unchanged
// execution manager's controllers run over control::MirrorHardware.
#include "bridge/ros_hardware.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/ros_node.h"
#include "control/controller_manager.h"
#include "control/hardware_interface.h"
#include "control/knowledge.h"
#include "control/velocity_limits.h"
#include "ros_test_env.h"
#include "temp_folder.h"
#include "twin/cell.h"
#include "twin/cell_config.h"
#include "twin/mujoco_handles.h"

namespace conchrc::bridge {
namespace {

constexpr double kPeriod = 0.01;

class RosHardwareTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    folder_ = new conchrc::testing::TempFolder();
    master_ = new conchrc::testing::RosMaster(folder_->path() / "ros");
    node_ = new RosNode("conchrc_ros_hardware_test", master_->uri(), 30.0);
    cell_ = new twin::Cell(twin::Cell::Build(twin::LoadCellConfig(twin::DefaultCellPath())));
  }
  static void TearDownTestSuite() {
    delete cell_;
    delete node_;
    delete master_;
    delete folder_;
  }
  template <typename Predicate>
  static bool SpinUntil(Predicate done) {
    for (int i = 0; i < 1000 && !done(); ++i) node_->SpinFor(0.01);
    return done();
  }

  static conchrc::testing::TempFolder* folder_;
  static conchrc::testing::RosMaster* master_;
  static RosNode* node_;
  static twin::Cell* cell_;
};
conchrc::testing::TempFolder* RosHardwareTest::folder_ = nullptr;
conchrc::testing::RosMaster* RosHardwareTest::master_ = nullptr;
RosNode* RosHardwareTest::node_ = nullptr;
twin::Cell* RosHardwareTest::cell_ = nullptr;

// The twin's model with the execution manager's controllers over the mirror over RosHardware.
struct Rig {
  Rig(const twin::Cell& cell, RosNode& node, bool dry_run)
      : config(DefaultBridgeConfig()),
        model(mj_copyModel(nullptr, &cell.model())),
        data(twin::MakeData(*model, cell.home_key())),
        controllers(*model, kPeriod),
        random(3) {
    mj_forward(model.get(), data.get());
    control::ExecutionConfig execution;
    execution.names = cell.controller_names();
    manager = std::make_unique<control::ExecutionManager>(std::move(execution), model.get(), *data,
                                                          &controllers, &random);
    manager->knowledge() = control::DefaultKnowledge(*model, *data, cell.places().robots);
    hardware = std::make_unique<RosHardware>(node, config, dry_run);
    mirror = std::make_unique<control::MirrorHardware>(
        *model, *data, MirrorConfigFromBridge(config, cell.controller_names(), *model),
        hardware.get());
    hardware->Connect(mirror.get(), *model, *data);
    cycle = std::make_unique<control::ControlCycle>(*model, &controllers, mirror.get());
  }
  // Joint states of the robot whose joints `mapping` lists, at the home configuration.
  JointStateMsg HomeStates(const std::vector<JointMapping>& mapping, double stamp) const {
    JointStateMsg message;
    message.header.stamp = stamp;
    for (const JointMapping& joint : mapping) {
      const int id = mj_name2id(model.get(), mjOBJ_JOINT, joint.twin.c_str());
      message.name.push_back(joint.robot);
      message.position.push_back(data->qpos[model->jnt_qposadr[id]]);
      message.velocity.push_back(0.0);
    }
    return message;
  }
  // The base where it started: odometry's zero.
  OdometryMsg HomeOdometry(double stamp) const {
    OdometryMsg odom;
    odom.header.stamp = stamp;
    return odom;
  }
  void Cycle(double t) {
    hardware->SetTime(t);
    mirror->SetTime(t);
    ASSERT_TRUE(cycle->Run(*model, data.get()));
  }

  BridgeConfig config;
  twin::MjModelPtr model;
  twin::MjDataPtr data;
  control::ControllerManager controllers;
  std::mt19937_64 random;
  std::unique_ptr<control::ExecutionManager> manager;
  std::unique_ptr<RosHardware> hardware;
  std::unique_ptr<control::MirrorHardware> mirror;
  std::unique_ptr<control::ControlCycle> cycle;
};

TEST_F(RosHardwareTest, MalformedStatesAreCountedAndIgnoredCommandsKeepTheLimitsAndStopWhenStale) {
  Rig rig(*cell_, *node_, /*dry_run=*/false);
  Publisher<JointStateMsg> baxter = node_->Advertise<JointStateMsg>("/robot/joint_states", 10);
  Publisher<JointStateMsg> youbot = node_->Advertise<JointStateMsg>("joint_states", 10);
  Publisher<OdometryMsg> odom = node_->Advertise<OdometryMsg>("odom", 10);
  std::vector<JointCommandMsg> limb;
  std::vector<TwistMsg> twists;
  std::vector<JointVelocitiesMsg> arm;
  Subscription s1 = node_->Subscribe<JointCommandMsg>(
      "/robot/limb/left/joint_command", 100, [&](const JointCommandMsg& m) { limb.push_back(m); });
  Subscription s2 =
      node_->Subscribe<TwistMsg>("cmd_vel", 100, [&](const TwistMsg& m) { twists.push_back(m); });
  Subscription s3 =
      node_->Subscribe<JointVelocitiesMsg>("arm_1/arm_controller/velocity_command", 100,
                                           [&](const JointVelocitiesMsg& m) { arm.push_back(m); });
  ASSERT_TRUE(SpinUntil([&] {
    return baxter.subscribers() > 0 && youbot.subscribers() > 0 && odom.subscribers() > 0 &&
           s1.publishers() > 0 && s2.publishers() > 0 && s3.publishers() > 0;
  }));

  double t = 100.0;
  rig.hardware->SetTime(t);
  // malformed: an unknown joint, a NaN, a short position array, a stale stamp; odometry NaN
  JointStateMsg unknown = rig.HomeStates(rig.config.baxter.joints, t);
  unknown.name[0] = "torso_t9";
  JointStateMsg nan = rig.HomeStates(rig.config.baxter.joints, t);
  nan.position[3] = std::numeric_limits<double>::quiet_NaN();
  JointStateMsg short_array = rig.HomeStates(rig.config.youbot.joints, t);
  short_array.position.pop_back();
  JointStateMsg stale = rig.HomeStates(rig.config.youbot.joints, t - 1.0);
  OdometryMsg bad_odom = rig.HomeOdometry(t);
  bad_odom.twist.linear[0] = std::numeric_limits<double>::infinity();
  baxter.Publish(unknown);
  baxter.Publish(nan);
  youbot.Publish(short_array);
  youbot.Publish(stale);
  odom.Publish(bad_odom);
  ASSERT_TRUE(SpinUntil([&] { return rig.hardware->rejected_total() == 5; }));
  EXPECT_EQ(rig.hardware->baxter_validator().rejected(control::StateRejection::kUnknownJoint), 1);
  EXPECT_EQ(rig.hardware->baxter_validator().rejected(control::StateRejection::kNonFinite), 1);
  EXPECT_EQ(rig.hardware->youbot_validator().rejected(control::StateRejection::kWrongLength), 1);
  EXPECT_EQ(rig.hardware->youbot_validator().rejected(control::StateRejection::kStale), 1);
  EXPECT_EQ(rig.hardware->counts().rejected_odometry, 1);
  EXPECT_EQ(rig.hardware->counts().joint_states, 0);  // none acted on
  rig.Cycle(t);
  EXPECT_EQ(rig.mirror->watchdog().state(), control::WatchdogState::kWaiting);

  // well-formed states each period: the robots run; a base move and an arm move go out
  ASSERT_TRUE(rig.manager->Start(control::Agent::kYoubotBase,
                                 {control::ActionKind::kMoveTo, control::Target::kOperator}, t));
  ASSERT_TRUE(rig.manager->Start(control::Agent::kBaxterLeft,
                                 {control::ActionKind::kApproach, control::Target::kHandover}, t));
  for (int i = 0; i < 150; ++i) {
    const long long before = rig.hardware->counts().joint_states;
    const long long odometry = rig.hardware->counts().odometry;
    baxter.Publish(rig.HomeStates(rig.config.baxter.joints, t));
    youbot.Publish(rig.HomeStates(rig.config.youbot.joints, t));
    odom.Publish(rig.HomeOdometry(t));
    ASSERT_TRUE(SpinUntil([&] {
      return rig.hardware->counts().joint_states == before + 2 &&
             rig.hardware->counts().odometry == odometry + 1;
    }));
    rig.Cycle(t);
    t += kPeriod;
  }
  EXPECT_TRUE(rig.mirror->watchdog().running());
  ASSERT_TRUE(SpinUntil([&] { return limb.size() >= 100 && twists.size() >= 100; }));
  double largest_joint = 0.0, largest_planar = 0.0, largest_yaw = 0.0;
  for (const JointCommandMsg& m : limb) {
    EXPECT_EQ(m.mode, JointCommandMsg::kVelocityMode);
    ASSERT_EQ(m.names.size(), 7u);
    EXPECT_EQ(m.names[0], "left_s0");
    for (const double v : m.command) largest_joint = std::max(largest_joint, std::abs(v));
  }
  for (const JointVelocitiesMsg& m : arm) {
    for (const JointValueMsg& v : m.velocities) {
      EXPECT_EQ(v.unit, "s^-1 rad");
      largest_joint = std::max(largest_joint, std::abs(v.value));
    }
  }
  for (const TwistMsg& m : twists) {
    largest_planar = std::max(largest_planar, std::hypot(m.linear[0], m.linear[1]));
    largest_yaw = std::max(largest_yaw, std::abs(m.angular[2]));
  }
  EXPECT_GT(largest_joint, 0.05);  // the limb did move
  EXPECT_GT(largest_planar, 0.05);
  EXPECT_LE(largest_joint, control::kArmJointSpeedLimit);
  EXPECT_LE(largest_planar, control::kBaseLinearSpeedLimit);
  EXPECT_LE(largest_yaw, control::kBaseAngularSpeedLimit);

  // the robots fall silent: within the watchdog age and a period, zero velocity everywhere
  const double silent_from = t;
  while (rig.mirror->watchdog().running()) {
    rig.Cycle(t);
    t += kPeriod;
    ASSERT_LE(t - silent_from, rig.config.watchdog_age + 2 * kPeriod);
  }
  const size_t limb_before = limb.size(), twists_before = twists.size();
  ASSERT_TRUE(
      SpinUntil([&] { return limb.size() > limb_before && twists.size() > twists_before; }));
  for (const double v : limb.back().command) EXPECT_EQ(v, 0.0);
  EXPECT_EQ(twists.back().linear[0], 0.0);
  EXPECT_EQ(twists.back().linear[1], 0.0);
  EXPECT_EQ(twists.back().angular[2], 0.0);
  EXPECT_TRUE(rig.manager->busy(control::Agent::kYoubotBase));  // paused, not failed
}

TEST_F(RosHardwareTest, DryRunPublishesNothingToTheRobots) {
  Rig rig(*cell_, *node_, /*dry_run=*/true);
  std::vector<TwistMsg> twists;
  Subscription s =
      node_->Subscribe<TwistMsg>("cmd_vel", 100, [&](const TwistMsg& m) { twists.push_back(m); });
  Publisher<JointStateMsg> baxter = node_->Advertise<JointStateMsg>("/robot/joint_states", 10);
  ASSERT_TRUE(SpinUntil([&] { return baxter.subscribers() > 0; }));
  double t = 50.0;
  for (int i = 0; i < 20; ++i, t += kPeriod) rig.Cycle(t);  // stale: stop frames
  node_->SpinFor(0.3);
  EXPECT_GT(rig.hardware->counts().frames, 0);
  EXPECT_EQ(rig.hardware->counts().published, 0);
  EXPECT_TRUE(twists.empty());
}

}  // namespace
}  // namespace conchrc::bridge
