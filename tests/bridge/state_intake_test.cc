// The bridge's intake of the robots' state messages (bridge/state_intake.h), without ROS: what is
// malformed or stale is counted and never reaches the mirror; what is well formed does, with the
// odometry taken from where the base started.
#include "bridge/state_intake.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "bridge/bridge_config.h"
#include "control/mirror_hardware.h"
#include "twin/cell.h"
#include "twin/cell_config.h"
#include "twin/mujoco_handles.h"

namespace conchrc::bridge {
namespace {

class StateIntakeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    cell_ = new twin::Cell(twin::Cell::Build(twin::LoadCellConfig(twin::DefaultCellPath())));
  }
  static void TearDownTestSuite() { delete cell_; }

  class Robots final : public control::CommandSink {
   public:
    void Send(const control::CommandFrame& /*frame*/) override {}
  };

  StateIntakeTest()
      : config_(LoadBridgeConfig(DefaultBridgeConfigPath(CONCHRC_MODELS_DIR))),
        data_(twin::MakeData(cell_->model(), cell_->home_key())) {
    mj_forward(&cell_->model(), data_.get());
    mirror_ = std::make_unique<control::MirrorHardware>(
        cell_->model(), *data_,
        MirrorConfigFromBridge(config_, cell_->controller_names(), cell_->model()), &robots_);
    intake_ = std::make_unique<StateIntake>(config_, mirror_.get(), cell_->model(), *data_);
    intake_->SetTime(10.0);
  }

  JointStateMsg YoubotStates(double stamp) const {
    JointStateMsg m;
    m.header.stamp = stamp;
    for (const JointMapping& joint : config_.youbot.joints) {
      m.name.push_back(joint.robot);
      m.position.push_back(0.1);
    }
    return m;
  }

  static twin::Cell* cell_;
  BridgeConfig config_;
  twin::MjDataPtr data_;
  Robots robots_;
  std::unique_ptr<control::MirrorHardware> mirror_;
  std::unique_ptr<StateIntake> intake_;
};
twin::Cell* StateIntakeTest::cell_ = nullptr;

TEST_F(StateIntakeTest, MalformedOrStaleStatesAreCountedAndNeverMirrored) {
  JointStateMsg short_positions = YoubotStates(10.0);
  short_positions.position.pop_back();
  intake_->OnJointState(StateSource::kYoubot, short_positions);
  intake_->OnJointState(StateSource::kYoubot, YoubotStates(10.0 - 10 * config_.watchdog_age));
  JointStateMsg nan = YoubotStates(10.0);
  nan.position[0] = std::numeric_limits<double>::quiet_NaN();
  intake_->OnJointState(StateSource::kYoubot, nan);
  OdometryMsg odom;
  odom.header.stamp = 10.0;
  odom.twist.angular[2] = std::numeric_limits<double>::infinity();
  intake_->OnOdometry(odom);
  PoseStampedMsg pose;
  pose.header.stamp = 10.0;
  pose.pose.orientation = {0.0, 0.0, 0.0, 0.0};  // cannot be normalised
  intake_->OnPose(0, pose);

  EXPECT_EQ(intake_->validator(StateSource::kYoubot).rejected_total(), 3);
  EXPECT_EQ(intake_->counts().rejected_odometry, 1);
  EXPECT_EQ(intake_->counts().rejected_poses, 1);
  EXPECT_EQ(intake_->rejected_total(), 5);
  EXPECT_EQ(intake_->counts().joint_states + intake_->counts().odometry + intake_->counts().poses,
            0);
}

TEST_F(StateIntakeTest, WellFormedStatesReachTheMirrorOnItsClock) {
  intake_->SetClockOrigin(1000.0);  // the robots' clock runs 1000 s ahead of the mirror's
  intake_->OnJointState(StateSource::kYoubot, YoubotStates(1010.0));
  OdometryMsg odom;
  odom.header.stamp = 1010.0;
  odom.pose.position = {0.5, 0.0, 0.0};  // half a metre forward of where the base started
  intake_->OnOdometry(odom);
  EXPECT_EQ(intake_->counts().joint_states, 1);
  EXPECT_EQ(intake_->counts().odometry, 1);
  EXPECT_EQ(intake_->rejected_total(), 0);

  // the mirror now reads those states into a model's data
  twin::MjDataPtr mirrored = twin::MakeData(cell_->model(), cell_->home_key());
  mirror_->SetTime(10.0);
  static_cast<void>(mirror_->Read(cell_->model(), mirrored.get()));
  const JointMapping& first = config_.youbot.joints.front();
  const int joint = mj_name2id(&cell_->model(), mjOBJ_JOINT, first.twin.c_str());
  ASSERT_GE(joint, 0);
  EXPECT_DOUBLE_EQ(mirrored->qpos[cell_->model().jnt_qposadr[joint]], 0.1);
}

}  // namespace
}  // namespace conchrc::bridge
