#include "control/resolved_rate.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <limits>
#include <memory>
#include <numbers>
#include <random>

#include "control/base_controller.h"
#include "control/controller_manager.h"
#include "control/site_kinematics.h"
#include "tests/control/cell_fixture.h"
#include "tests/control/control_test_util.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"
#include "twin/physics_loop.h"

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

// A push along the motion (a contact on the arm) must not carry a joint over 0.6 rad/s: the
// governor scales the whole command for the measured excess at every physics step. Joint goal
// on the Baxter arm at the twin's 100 Hz rate, every joint pushed its own way for 1 s.
TEST_F(ResolvedRateTest, KeepsTheJointLimitWhenPushedAlongTheMotion) {
  model_ = twin::LoadModelFromString(control::testing::kBaxterArmMjcf);
  data_ = twin::MakeData(*model_, 0);
  manager_ = std::make_unique<ControllerManager>(*model_, 0.01);
  ArmControllerConfig config;
  config.actuators.assign(control::testing::kBaxterActuators.begin(),
                          control::testing::kBaxterActuators.end());
  config.site = "ee";
  arm_ = &manager_->Add(std::make_unique<ArmController>(config), *model_, *data_);
  const ServoGroup& group = arm_->group();
  Eigen::VectorXd goal(group.size()), direction(group.size());
  for (int i = 0; i < group.size(); ++i) {
    const double q = data_->qpos[group.qpos_address(i)];
    goal[i] = q + (i % 2 == 0 ? 0.9 : -0.9) * (q + 0.9 < group.upper(i) ? 1.0 : -1.0);
    goal[i] = std::clamp(goal[i], group.lower(i) + 0.05, group.upper(i) - 0.05);
    direction[i] = goal[i] > q ? 1.0 : -1.0;
  }
  arm_->SetJointGoal(goal);
  const RunStats stats =
      RunUntilFinished(manager_.get(), 0, *model_, data_.get(), group, 15.0, [&] {
        // from 0.4 s, building up over 0.2 s to 1.5 N m (the held object scraping a finger in
        // the twin pushed left_w1 with 1.4 N m; no controller could undo a step's first physics
        // step), held to 1.4 s
        const double push =
            data_->time < 1.4 ? std::clamp((data_->time - 0.4) / 0.2, 0.0, 1.0) : 0.0;
        for (int i = 0; i < group.size(); ++i) {
          data_->qfrc_applied[group.dof_address(i)] = 1.5 * push * direction[i];
        }
      });
  EXPECT_EQ(stats.result.status, Status::kDone) << ToString(stats.result.reason);
  EXPECT_LE(stats.max_joint_speed, kArmJointSpeedLimit + 1e-3);
  std::printf("  pushed arm: max joint speed %.4f rad/s\n", stats.max_joint_speed);
}

// A goal that accepts any rotation about the site's z axis (a held cylinder's axis): a goal at
// the present pose but turned 2 rad about that axis is reached where the arm is, without turning
// (the wrist staying after an inspection's view); a far goal turned so is reached in position and
// in where the axis points, whatever the turn about it; the same goal as a full pose turns.
TEST_F(ResolvedRateTest, AGoalWithAFreeAxisAcceptsAnyRotationAboutIt) {
  Load(control::testing::kBaxterArmMjcf, control::testing::kBaxterActuators);
  const ServoGroup& group = arm_->group();
  const Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  const Eigen::Matrix3d turn = RotationFromVector(2.0 * axis);
  const SitePose here = GetSitePose(*data_, arm_->site());
  Eigen::VectorXd before(group.size());
  for (int i = 0; i < group.size(); ++i) before[i] = data_->qpos[group.qpos_address(i)];
  arm_->SetPoseGoal(here.position, here.rotation * turn, PoseMotion::kJointInterpolated, axis);
  RunStats stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), group, 5.0);
  EXPECT_EQ(stats.result.status, Status::kDone) << ToString(stats.result.reason);
  EXPECT_LT(arm_->orientation_error(), 1.0 * kDegree);
  for (int i = 0; i < group.size(); ++i) {
    EXPECT_NEAR(data_->qpos[group.qpos_address(i)], before[i], 0.01) << "joint " << i;
  }

  std::mt19937_64 rng(26);
  const SitePose far = PoseAt(RandomConfiguration(&rng, 0.6));
  arm_->SetPoseGoal(far.position, far.rotation * turn, PoseMotion::kJointInterpolated, axis);
  stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), group, 15.0);
  EXPECT_EQ(stats.result.status, Status::kDone) << ToString(stats.result.reason);
  EXPECT_LE(stats.max_joint_speed, kArmJointSpeedLimit);
  EXPECT_LE(stats.max_range_excess, 0.0);
  SitePose reached = GetSitePose(*data_, arm_->site());
  EXPECT_LT((reached.position - far.position).norm(), 0.005);
  const double pointing =
      std::acos(std::clamp((reached.rotation * axis).dot(far.rotation * turn * axis), -1.0, 1.0));
  EXPECT_LT(pointing, 1.0 * kDegree);
  // the turn about the axis was left alone: not the goal's
  EXPECT_GT(RotationError(far.rotation * turn, reached.rotation).norm(), 10.0 * kDegree);

  // a full pose goal (no free axis) turns the site to the goal's rotation
  arm_->SetPoseGoal(far.position, far.rotation * turn, PoseMotion::kJointInterpolated);
  stats = RunUntilFinished(manager_.get(), 0, *model_, data_.get(), group, 15.0);
  EXPECT_EQ(stats.result.status, Status::kDone) << ToString(stats.result.reason);
  reached = GetSitePose(*data_, arm_->site());
  EXPECT_LT(RotationError(far.rotation * turn, reached.rotation).norm(), 1.0 * kDegree);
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

// The cell's own arms (URDF models, contacts, gravity compensation, the twin's 100 Hz control
// rate in twin::PhysicsLoop): from seeded random reachable targets each arm converges within
// 5 mm and 1 degree, and at EVERY physics step no arm joint is measured faster than 0.6 rad/s,
// the base faster than 0.4 m/s or 0.3 rad/s, and no joint of the arm leaves its range. Prints
// the efficiency (time / kinematic lower bound: largest joint displacement / 0.6 rad/s).
class CellArmTest : public conchrc::testing::MujocoTest {
 protected:
  struct Check {
    double joint_speed = 0.0;   // largest |qvel| of any arm joint of either robot, rad/s
    double base_linear = 0.0;   // m/s
    double base_angular = 0.0;  // rad/s
    double range_excess = 0.0;  // largest distance outside the range, driven arm, rad
  };

  void ReachInTheCell(const testing::CellArmNames& names, uint64_t seed, int targets,
                      double spread) {
    const twin::Cell& cell = testing::SharedCell(0.02);
    twin::PhysicsLoop loop(cell);
    const mjModel& model = loop.model();
    ArmControllerConfig config;
    config.name = names.label;
    config.actuators = names.actuators;
    config.site = names.site;
    auto& arm =
        loop.controllers().Add(std::make_unique<ArmController>(config), model, *loop.data());
    const ServoGroup& group = arm.group();
    std::vector<int> arm_dofs;
    for (const twin::CellRobot& robot : cell.robots()) {
      for (size_t j = 0; j < robot.joints.size(); ++j) {
        const std::string n = mj_id2name(&model, mjOBJ_JOINT, robot.joints[j]);
        if (n.rfind("base_", 0) == 0 || n.find("finger") != std::string::npos || n == "head_pan") {
          continue;
        }
        arm_dofs.push_back(model.jnt_dofadr[robot.joints[j]]);
      }
    }
    const int bx = model.jnt_dofadr[cell.JointId("base_x")];
    const int by = model.jnt_dofadr[cell.JointId("base_y")];
    const int bt = model.jnt_dofadr[cell.JointId("base_theta")];
    twin::MjDataPtr scratch = twin::MakeData(model, cell.home_key());
    const int home_contacts = scratch->ncon;
    std::mt19937_64 rng(seed);
    Check check;
    double sum_ratio = 0.0, max_ratio = 0.0, max_position = 0.0, max_orientation = 0.0;
    for (int k = 0; k < targets; ++k) {
      // a random configuration near home, inside the ranges, without new contacts: reachable
      Eigen::VectorXd goal_q(group.size()), start_q(group.size());
      for (int attempt = 0; attempt < 100; ++attempt) {
        mju_copy(scratch->qpos, model.key_qpos + model.nq * cell.home_key(), model.nq);
        for (int i = 0; i < group.size(); ++i) {
          const double home = model.key_qpos[model.nq * cell.home_key() + group.qpos_address(i)];
          const double lo = std::max(group.lower(i) + 0.1, home - spread);
          const double hi = std::min(group.upper(i) - 0.1, home + spread);
          goal_q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
          scratch->qpos[group.qpos_address(i)] = goal_q[i];
        }
        mj_fwdPosition(&model, scratch.get());
        if (scratch->ncon <= home_contacts) break;
      }
      const SitePose goal = GetSitePose(*scratch, arm.site());
      for (int i = 0; i < group.size(); ++i) start_q[i] = loop.data()->qpos[group.qpos_address(i)];
      arm.SetPoseGoal(goal.position, goal.rotation);
      const double start = loop.time();
      UpdateResult result{Status::kRunning, FailureReason::kNone};
      while (loop.time() - start < 20.0) {
        ASSERT_TRUE(loop.Step()) << loop.warnings();
        const mjData& d = *loop.data();
        for (int dof : arm_dofs)
          check.joint_speed = std::max(check.joint_speed, std::abs(d.qvel[dof]));
        check.base_linear = std::max(check.base_linear, std::hypot(d.qvel[bx], d.qvel[by]));
        check.base_angular = std::max(check.base_angular, std::abs(d.qvel[bt]));
        for (int i = 0; i < group.size(); ++i) {
          const double q = d.qpos[group.qpos_address(i)];
          check.range_excess =
              std::max({check.range_excess, group.lower(i) - q, q - group.upper(i)});
        }
        result = loop.controllers().last_result(0);
        if (result.status != Status::kRunning && loop.time() - start > 0.02) break;
      }
      SCOPED_TRACE(::testing::Message() << names.label << " target " << k);
      EXPECT_EQ(result.status, Status::kDone) << ToString(result.reason);
      mj_kinematics(&model, loop.data());
      const SitePose reached = GetSitePose(*loop.data(), arm.site());
      const double position = (reached.position - goal.position).norm();
      const double orientation = RotationError(goal.rotation, reached.rotation).norm();
      EXPECT_LT(position, 0.005);
      EXPECT_LT(orientation, 1.0 * kDegree);
      double largest = 0.0;
      for (int i = 0; i < group.size(); ++i) {
        largest =
            std::max(largest, std::abs(loop.data()->qpos[group.qpos_address(i)] - start_q[i]));
      }
      const double ratio = (loop.time() - start) / (largest / kArmJointSpeedLimit);
      std::printf("    target %d: %.2f s, bound %.2f s (largest joint move %.3f rad), ratio %.2f\n",
                  k, loop.time() - start, largest / kArmJointSpeedLimit, largest, ratio);
      sum_ratio += ratio;
      max_ratio = std::max(max_ratio, ratio);
      max_position = std::max(max_position, position);
      max_orientation = std::max(max_orientation, orientation);
    }
    std::printf(
        "  %-12s %d targets: efficiency mean %.2f max %.2f; error max %.2f mm %.2f deg; "
        "max arm joint %.4f rad/s, base %.4f m/s %.4f rad/s\n",
        names.label, targets, sum_ratio / targets, max_ratio, 1000 * max_position,
        max_orientation / kDegree, check.joint_speed, check.base_linear, check.base_angular);
    EXPECT_LE(check.joint_speed, kArmJointSpeedLimit + 1e-3);
    EXPECT_LE(check.base_linear, kBaseLinearSpeedLimit + 1e-3);
    EXPECT_LE(check.base_angular, kBaseAngularSpeedLimit + 1e-3);
    EXPECT_LE(check.range_excess, 0.0);
  }

  enum class Switch { kPoseGoalBack, kJointGoalBack, kStop };

  // The arm cruises towards a target 0.6 rad away on every joint (up or down, seeded); at full
  // speed its goal switches back to where it started (a reversal in joint space: the worst case of
  // a behaviour switching goals with the arm moving), as a pose goal or a joint goal, or it is
  // stopped (Hold). Returns the largest measured arm joint speed at any physics step until the
  // switched goal is reached and 0.5 s after the switch.
  double SwitchAtFullSpeed(const testing::CellArmNames& names, Switch what, uint64_t seed) {
    const twin::Cell& cell = testing::SharedCell(0.02);
    twin::PhysicsLoop loop(cell);
    const mjModel& model = loop.model();
    ArmControllerConfig config;
    config.name = names.label;
    config.actuators = names.actuators;
    config.site = names.site;
    auto& arm =
        loop.controllers().Add(std::make_unique<ArmController>(config), model, *loop.data());
    const ServoGroup& group = arm.group();
    Eigen::VectorXd start_q(group.size()), goal_q(group.size());
    twin::MjDataPtr scratch = twin::MakeData(model, cell.home_key());
    std::mt19937_64 rng(seed);
    for (int i = 0; i < group.size(); ++i) {
      // 0.6 rad up or down (seeded), inside the range
      start_q[i] = loop.data()->qpos[group.qpos_address(i)];
      const double up = start_q[i] + 0.6, down = start_q[i] - 0.6;
      const bool fits_up = up <= group.upper(i) - 0.1, fits_down = down >= group.lower(i) + 0.1;
      goal_q[i] = fits_up && (!fits_down || std::bernoulli_distribution(0.5)(rng)) ? up : down;
      scratch->qpos[group.qpos_address(i)] = goal_q[i];
    }
    mj_kinematics(&model, scratch.get());
    const SitePose start = GetSitePose(*loop.data(), arm.site());
    const SitePose goal = GetSitePose(*scratch, arm.site());
    if (what == Switch::kJointGoalBack) {
      arm.SetJointGoal(goal_q);
    } else {
      arm.SetPoseGoal(goal.position, goal.rotation);
    }
    double fastest = 0.0;
    double switched = -1.0;
    UpdateResult result{Status::kRunning, FailureReason::kNone};
    while (loop.time() < 15.0) {
      EXPECT_TRUE(loop.Step()) << loop.warnings();
      for (int i = 0; i < group.size(); ++i) {
        fastest = std::max(fastest, std::abs(loop.data()->qvel[group.dof_address(i)]));
      }
      // cruising at the limit (the command at 0.95 x 0.6 rad/s, 0.3 s after the start)
      if (switched < 0 && loop.time() > 0.3 &&
          group.velocity().cwiseAbs().maxCoeff() >= 0.95 * 0.6 - 1e-9) {
        switched = loop.time();
        if (what == Switch::kStop) {
          arm.Hold();
        } else if (what == Switch::kJointGoalBack) {
          arm.SetJointGoal(start_q);
        } else {
          arm.SetPoseGoal(start.position, start.rotation);
        }
        continue;
      }
      result = loop.controllers().last_result(0);
      if (switched >= 0 && result.status != Status::kRunning && loop.time() - switched > 0.5) {
        break;
      }
    }
    EXPECT_GE(switched, 0.0) << names.label << ": never at full speed";
    EXPECT_EQ(result.status, Status::kDone) << names.label << " " << ToString(result.reason);
    return fastest;
  }
};

// A goal switched with the arm at full speed, the other way, or a stop (issue 4: Baxter's right
// arm turning to the camera and the youBot's pre-grasp to straight-in switch each measured one
// step over the limit, 0.687 and 0.699 rad/s, where the reference velocity jumped at a switch;
// before the fix this test measured 0.66 to 0.77 rad/s after the reversals and 0.62 after the
// stop): the command's change is limited as a whole and the servo reference velocity ramps, so
// no arm joint is measured over 0.6 rad/s at any physics step. No numerical slack: the governor
// holds the measured speeds near 0.97 x the limit (0.584 rad/s at most here).
TEST_F(CellArmTest, AGoalSwitchedAtFullSpeedKeepsTheLimitAtEveryStep) {
  for (const testing::CellArmNames& names : testing::CellArms()) {
    for (const Switch what : {Switch::kPoseGoalBack, Switch::kJointGoalBack, Switch::kStop}) {
      const char* label = what == Switch::kStop            ? "stop"
                          : what == Switch::kJointGoalBack ? "joint goal back"
                                                           : "pose goal back";
      const double fastest = SwitchAtFullSpeed(names, what, 44);
      std::printf("  %-12s %-15s at full speed: max arm joint speed %.4f rad/s\n", names.label,
                  label, fastest);
      EXPECT_LE(fastest, kArmJointSpeedLimit) << names.label << " " << label;
    }
  }
}

TEST_F(CellArmTest, BaxterLeftArmReachesRandomTargetsWithinLimitsAtEveryStep) {
  ReachInTheCell(testing::CellArms()[0], 41, 5, 0.6);
}

TEST_F(CellArmTest, BaxterRightArmReachesRandomTargetsWithinLimitsAtEveryStep) {
  ReachInTheCell(testing::CellArms()[1], 42, 5, 0.6);
}

TEST_F(CellArmTest, YoubotArmReachesRandomTargetsWithinLimitsAtEveryStep) {
  ReachInTheCell(testing::CellArms()[2], 43, 5, 0.5);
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
