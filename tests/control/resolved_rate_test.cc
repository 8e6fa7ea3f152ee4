#include "control/resolved_rate.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include "control/controller_manager.h"
#include "control/site_kinematics.h"
#include "tests/control/control_test_util.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

using testing::RunStats;
using testing::RunUntilFinished;

constexpr double kDegree = std::numbers::pi / 180.0;
constexpr double kControlPeriod = 0.004;  // 250 Hz on a 2 ms physics step

class ResolvedRateTest : public conchrc::testing::MujocoTest {
 protected:
  template <size_t N>
  void Load(const char* mjcf, const std::array<std::string, N>& actuators) {
    model_ = twin::LoadModelFromString(mjcf);
    data_ = twin::MakeData(*model_, 0);
    scratch_ = twin::MakeData(*model_, 0);
    manager_ = std::make_unique<ControllerManager>(*model_, kControlPeriod);
    ArmControllerConfig config;
    config.actuators.assign(actuators.begin(), actuators.end());
    config.site = "ee";
    arm_ = &manager_->Add(std::make_unique<ArmController>(config), *model_, *data_);
  }

  // A random configuration within `spread` of home, kept 0.1 rad inside every range.
  Eigen::VectorXd RandomConfiguration(std::mt19937_64* rng, double spread) {
    const ServoGroup& group = arm_->group();
    Eigen::VectorXd q(group.size());
    for (int i = 0; i < group.size(); ++i) {
      const double home = model_->key_qpos[group.qpos_address(i)];
      const double lo = std::max(group.lower(i) + 0.1, home - spread);
      const double hi = std::min(group.upper(i) - 0.1, home + spread);
      q[i] = std::uniform_real_distribution<double>(lo, hi)(*rng);
    }
    return q;
  }

  // The site pose at configuration q (a reachable target by construction).
  SitePose PoseAt(const Eigen::VectorXd& q) {
    const ServoGroup& group = arm_->group();
    for (int i = 0; i < group.size(); ++i) scratch_->qpos[group.qpos_address(i)] = q[i];
    mj_kinematics(model_.get(), scratch_.get());
    return GetSitePose(*scratch_, arm_->site());
  }

  // Drives to random reachable pose targets, checking limits and overshoot at every step. A
  // straight-line motion must not pass the goal along its line; any motion, once within 5 mm
  // of the goal, must stay within 5 mm (it converges without overshooting out of the ball).
  void ReachRandomTargets(uint64_t seed, int targets, double spread, PoseMotion motion) {
    std::mt19937_64 rng(seed);
    for (int k = 0; k < targets; ++k) {
      const SitePose goal = PoseAt(RandomConfiguration(&rng, spread));
      const Eigen::Vector3d start = GetSitePose(*data_, arm_->site()).position;
      const Eigen::Vector3d path = goal.position - start;
      const Eigen::Vector3d direction = path.normalized();
      double furthest = 0.0;
      bool inside = false;
      double worst_after_entry = 0.0;
      arm_->SetPoseGoal(goal.position, goal.rotation, motion);
      const RunStats stats =
          RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 15.0, [&] {
            mj_kinematics(model_.get(), data_.get());
            const Eigen::Vector3d p = GetSitePose(*data_, arm_->site()).position;
            furthest = std::max(furthest, (p - start).dot(direction));
            const double error = (p - goal.position).norm();
            inside = inside || error < 0.005;
            if (inside) worst_after_entry = std::max(worst_after_entry, error);
          });
      SCOPED_TRACE(::testing::Message() << "target " << k << " at " << goal.position.transpose()
                                        << ", distance " << path.norm());
      EXPECT_EQ(stats.result.status, Status::kDone) << ToString(stats.result.reason);
      EXPECT_LE(stats.max_joint_speed, kArmJointSpeedLimit);
      EXPECT_LE(stats.max_range_excess, 0.0);
      const SitePose reached = GetSitePose(*data_, arm_->site());
      EXPECT_LT((reached.position - goal.position).norm(), 0.005);
      EXPECT_LT(RotationError(goal.rotation, reached.rotation).norm(), 1.0 * kDegree);
      EXPECT_LT(worst_after_entry, 0.005);
      // no overshoot along the line of motion (1 mm of slack)
      if (motion == PoseMotion::kStraightLine) {
        EXPECT_LE(furthest, path.norm() + 0.001);
      }
    }
  }

  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
  twin::MjDataPtr scratch_;
  std::unique_ptr<ControllerManager> manager_;
  ArmController* arm_ = nullptr;
};

TEST_F(ResolvedRateTest, BaxterArmReachesRandomTargetsWithinLimits) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  ReachRandomTargets(21, 4, 0.8, PoseMotion::kJointInterpolated);
}

TEST_F(ResolvedRateTest, BaxterArmStraightLineMotionsStayOnTheLine) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  ReachRandomTargets(24, 3, 0.6, PoseMotion::kStraightLine);
}

TEST_F(ResolvedRateTest, YoubotArmReachesRandomTargetsWithinLimits) {
  Load(control::testing::kYoubotArmMjcf, control::testing::kYoubotActuators);
  ReachRandomTargets(22, 4, 0.5, PoseMotion::kJointInterpolated);
}

TEST_F(ResolvedRateTest, YoubotArmStraightLineMotionsStayOnTheLine) {
  Load(control::testing::kYoubotArmMjcf, control::testing::kYoubotActuators);
  ReachRandomTargets(25, 3, 0.4, PoseMotion::kStraightLine);
}

TEST_F(ResolvedRateTest, JointGoalsConvergeOnAStraightLineWithinLimits) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  std::mt19937_64 rng(23);
  for (int k = 0; k < 2; ++k) {
    const Eigen::VectorXd goal = RandomConfiguration(&rng, 1.0);
    arm_->SetJointGoal(goal);
    const RunStats stats =
        RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 15.0);
    EXPECT_EQ(stats.result.status, Status::kDone);
    EXPECT_LE(stats.max_joint_speed, kArmJointSpeedLimit);
    EXPECT_LE(stats.max_range_excess, 0.0);
    for (int i = 0; i < goal.size(); ++i) {
      EXPECT_NEAR(data_->qpos[arm_->group().qpos_address(i)], goal[i], 0.003) << "joint " << i;
    }
  }
}

TEST_F(ResolvedRateTest, UnreachableTargetStallsAndKeepsTheLimits) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  const SitePose here = GetSitePose(*data_, arm_->site());
  arm_->SetPoseGoal(here.position + Eigen::Vector3d(2.0, 0.0, 0.0), here.rotation);
  const RunStats stats =
      RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 20.0);
  EXPECT_EQ(stats.result.status, Status::kFailed);
  EXPECT_EQ(stats.result.reason, FailureReason::kStalled);
  EXPECT_LE(stats.max_joint_speed, kArmJointSpeedLimit);
  EXPECT_LE(stats.max_range_excess, 0.0);
}

TEST_F(ResolvedRateTest, InvalidGoalsFail) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  arm_->SetPoseGoal(Eigen::Vector3d(nan, 0, 0), Eigen::Matrix3d::Identity());
  RunStats stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 1.0);
  EXPECT_EQ(stats.result.status, Status::kFailed);
  EXPECT_EQ(stats.result.reason, FailureReason::kInvalidGoal);

  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q[3] = -1.0;  // e1 below its range (-0.05 .. 2.618)
  arm_->SetJointGoal(q);
  stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 1.0);
  EXPECT_EQ(stats.result.reason, FailureReason::kInvalidGoal);

  // a valid goal afterwards clears the failure
  arm_->Hold();
  stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), arm_->group(), 1.0);
  EXPECT_EQ(stats.result.status, Status::kDone);
}

TEST(ArmControllerConfig, RejectsInvalidOptions) {
  ArmControllerConfig config;
  config.actuators = {"a"};
  config.site = "ee";
  config.speed_margin = 1.5;
  EXPECT_THROW(ArmController{config}, ControllerConfigError);
  config.speed_margin = 0.9;
  config.site = "";
  EXPECT_THROW(ArmController{config}, ControllerConfigError);
}

}  // namespace
}  // namespace conchrc::control
