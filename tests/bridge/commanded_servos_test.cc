// CommandedServos, the controller serve-ros drives the twin's joints with: velocity commands move
// a joint at that velocity within the limit, stale ones stop it, position targets are reached at
// their speed, joint ranges hold, bad values are refused. On the control tests' inline Baxter arm
// (the cell's servo gains), stepped by the control module's ControllerManager.
#include "bridge/commanded_servos.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <memory>

#include "control/controller_manager.h"
#include "tests/control/test_models.h"
#include "twin/mujoco_handles.h"

namespace conchrc::bridge {
namespace {

class CommandedServosTest : public ::testing::Test {
 protected:
  CommandedServosTest()
      : model_(twin::LoadModelFromString(control::testing::kBaxterArmMjcf)),
        data_(twin::MakeData(*model_, mj_name2id(model_.get(), mjOBJ_KEY, "home"))),
        manager_(*model_, 0.01) {
    std::vector<std::string> actuators(control::testing::kBaxterActuators.begin(),
                                       control::testing::kBaxterActuators.end());
    servos_ = &manager_.Add(
        std::make_unique<CommandedServos>("arm", actuators, std::vector<double>(7, 0.6), 0.2),
        *model_, *data_);
  }

  void StepFor(double seconds) {
    const double end = data_->time + seconds;
    while (data_->time < end - 1e-9) {
      manager_.Step(*model_, data_.get());
      max_speed_ = std::max(max_speed_, std::abs(Velocity(3)));
    }
  }
  double Position(int i) const { return data_->qpos[servos_->group().qpos_address(i)]; }
  double Velocity(int i) const { return data_->qvel[servos_->group().dof_address(i)]; }
  // Renews the velocity command of joint i every 0.05 s for `seconds`.
  void Drive(int i, double velocity, double seconds) {
    for (double t = 0.0; t < seconds - 1e-9; t += 0.05) {
      ASSERT_TRUE(servos_->CommandVelocity(i, velocity, data_->time));
      StepFor(0.05);
    }
  }

  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
  control::ControllerManager manager_;
  CommandedServos* servos_ = nullptr;
  double max_speed_ = 0.0;
};

TEST_F(CommandedServosTest, AVelocityCommandMovesTheJointAtThatVelocity) {
  const double start = Position(3);  // e1
  Drive(3, 0.3, 1.0);
  EXPECT_NEAR(Position(3) - start, 0.3, 0.03);
  EXPECT_NEAR(Velocity(3), 0.3, 0.03);
  Drive(3, -0.2, 1.0);
  EXPECT_NEAR(Position(3) - start, 0.1, 0.03);
}

TEST_F(CommandedServosTest, CommandsAboveTheLimitAreClamped) {
  const double start = Position(3);
  Drive(3, 5.0, 1.0);
  EXPECT_NEAR(servos_->commanded_velocity(3), 0.6, 1e-9);
  EXPECT_LE(max_speed_, 0.6 * 1.05);
  EXPECT_NEAR(Position(3) - start, 0.6, 0.06);
}

TEST_F(CommandedServosTest, AStaleCommandStopsTheJointAndItHolds) {
  Drive(0, 0.4, 0.5);
  StepFor(0.5);  // no renewal: stale after 0.2 s
  EXPECT_EQ(servos_->commanded_velocity(0), 0.0);
  EXPECT_LT(std::abs(Velocity(0)), 0.01);
  const double held = Position(0);
  StepFor(1.0);
  EXPECT_NEAR(Position(0), held, 0.002);
}

TEST_F(CommandedServosTest, PositionTargetsAreReachedAtTheirSpeedAndRangesHold) {
  const double start = Position(1);  // s1, range -2.147 .. 1.047
  ASSERT_TRUE(servos_->CommandPosition(1, start + 0.2, 0.4, data_->time));
  StepFor(0.25);
  EXPECT_NEAR(Position(1) - start, 0.1, 0.03);  // half way at 0.4 rad/s
  StepFor(1.0);
  EXPECT_NEAR(Position(1), start + 0.2, 0.01);
  // a target beyond the range stops at the range
  ASSERT_TRUE(servos_->CommandPosition(1, 3.0, 0.6, data_->time));
  StepFor(4.0);
  EXPECT_NEAR(Position(1), servos_->group().upper(1), 0.01);
  EXPECT_LE(Position(1), servos_->group().upper(1) + 0.005);
}

TEST_F(CommandedServosTest, NonFiniteValuesAndBadIndicesAreRefused) {
  const double start = Position(2);
  EXPECT_FALSE(servos_->CommandVelocity(2, std::nan(""), data_->time));
  EXPECT_FALSE(servos_->CommandVelocity(2, std::numeric_limits<double>::infinity(), data_->time));
  EXPECT_FALSE(servos_->CommandPosition(2, std::nan(""), 0.5, data_->time));
  EXPECT_FALSE(servos_->CommandVelocity(7, 0.1, data_->time));
  EXPECT_FALSE(servos_->CommandVelocity(-1, 0.1, data_->time));
  StepFor(0.5);
  EXPECT_NEAR(Position(2), start, 0.002);
  EXPECT_EQ(servos_->IndexOf("a_e1"), 3);
  EXPECT_EQ(servos_->IndexOf("nothing"), -1);
}

}  // namespace
}  // namespace conchrc::bridge
