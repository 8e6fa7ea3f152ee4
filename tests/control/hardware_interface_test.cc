// The seam between controllers and robots (control/hardware_interface.h): one cycle reads,
// updates and writes in that order; a stale read keeps the controllers still; the twin's
// physics loop over the seam steps exactly as the physics loop stepped before it.
#include "control/hardware_interface.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include "tests/control/cell_fixture.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

// Claims one actuator and exports a fixed command for it; counts its updates.
class FixedController final : public Controller {
 public:
  explicit FixedController(std::string actuator) : actuators_{std::move(actuator)} {}
  std::string_view name() const override { return "fixed"; }
  std::span<const std::string> claimed_actuators() const override { return actuators_; }
  void Start(const mjModel& model, const mjData&) override {
    id_ = mj_name2id(&model, mjOBJ_ACTUATOR, actuators_[0].c_str());
  }
  UpdateResult Update(double, double, const mjModel&, mjData*) override {
    ++updates;
    return {Status::kRunning, FailureReason::kNone};
  }
  void Substep(const mjModel&, mjData*) override { ++substeps; }
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const override {
    by_actuator[static_cast<size_t>(id_)] = {0.25, 1.5, true};
  }
  int updates = 0;
  int substeps = 0;

 private:
  std::vector<std::string> actuators_;
  int id_ = -1;
};

// Hardware whose read status the test sets; records what each call saw.
class ScriptedHardware final : public HardwareInterface {
 public:
  explicit ScriptedHardware(bool exported) : exported_(exported) {}
  ReadStatus Read(const mjModel&, mjData* data) override {
    calls.push_back("read");
    data->time = now;
    return status;
  }
  bool Write(const mjModel&, mjData*, const CycleCommands& commands) override {
    calls.push_back(commands.tick ? "write tick" : "write");
    last = commands;
    if (!commands.actuators.empty()) seen = {commands.actuators.begin(), commands.actuators.end()};
    return write_ok;
  }
  bool takes_exported_commands() const override { return exported_; }
  ReadStatus status = ReadStatus::kOk;
  double now = 0.0;
  bool write_ok = true;
  std::vector<std::string> calls;
  CycleCommands last;
  std::vector<ActuatorCommand> seen;

 private:
  bool exported_;
};

class ControlCycleTest : public conchrc::testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = twin::LoadModelFromString(testing::kBaxterArmMjcf);
    data_ = twin::MakeData(*model_, 0);
  }
  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
};

TEST_F(ControlCycleTest, ReadsThenUpdatesThenWritesTheExportedCommands) {
  ControllerManager manager(*model_, 0.01);
  FixedController& fixed = manager.Add(std::make_unique<FixedController>("a_s1"), *model_, *data_);
  ScriptedHardware hardware(/*exported=*/true);
  ControlCycle cycle(*model_, &manager, &hardware);
  ASSERT_TRUE(cycle.Run(*model_, data_.get()));
  EXPECT_EQ(hardware.calls, (std::vector<std::string>{"read", "write tick"}));
  EXPECT_EQ(fixed.updates, 1);
  ASSERT_EQ(hardware.seen.size(), static_cast<size_t>(model_->nu));
  const int id = mj_name2id(model_.get(), mjOBJ_ACTUATOR, "a_s1");
  for (int a = 0; a < model_->nu; ++a) {
    const ActuatorCommand& c = hardware.seen[static_cast<size_t>(a)];
    EXPECT_EQ(c.set, a == id) << a;
    if (a == id) {
      EXPECT_EQ(c.velocity, 0.25);
      EXPECT_EQ(c.position, 1.5);
    }
  }
}

TEST_F(ControlCycleTest, BetweenTicksTheControllersSubstepAndTheTwinsHardwareGetsNoExport) {
  ControllerManager manager(*model_, 3 * model_->opt.timestep);
  FixedController& fixed = manager.Add(std::make_unique<FixedController>("a_s1"), *model_, *data_);
  ScriptedHardware hardware(/*exported=*/false);
  ControlCycle cycle(*model_, &manager, &hardware);
  for (int i = 0; i < 6; ++i) {
    hardware.now = i * model_->opt.timestep;
    ASSERT_TRUE(cycle.Run(*model_, data_.get()));
    EXPECT_TRUE(hardware.last.actuators.empty());
  }
  EXPECT_EQ(fixed.updates, 2);
  EXPECT_EQ(fixed.substeps, 4);
}

TEST_F(ControlCycleTest, AStaleReadKeepsTheControllersStillAndAFailedOneStopsTheCycle) {
  ControllerManager manager(*model_, 0.01);
  FixedController& fixed = manager.Add(std::make_unique<FixedController>("a_s1"), *model_, *data_);
  ScriptedHardware hardware(/*exported=*/true);
  ControlCycle cycle(*model_, &manager, &hardware);
  hardware.status = ReadStatus::kStale;
  ASSERT_TRUE(cycle.Run(*model_, data_.get()));
  EXPECT_EQ(fixed.updates, 0);
  EXPECT_EQ(fixed.substeps, 0);
  EXPECT_EQ(hardware.last.read, ReadStatus::kStale);
  EXPECT_FALSE(hardware.last.tick);
  EXPECT_TRUE(hardware.last.actuators.empty());
  EXPECT_EQ(cycle.last_read(), ReadStatus::kStale);

  hardware.status = ReadStatus::kFailed;
  hardware.calls.clear();
  EXPECT_FALSE(cycle.Run(*model_, data_.get()));
  EXPECT_EQ(hardware.calls, (std::vector<std::string>{"read"}));  // no write after a failure
  hardware.status = ReadStatus::kOk;
  hardware.write_ok = false;
  EXPECT_FALSE(cycle.Run(*model_, data_.get()));
  EXPECT_EQ(fixed.updates, 1);
}

// The twin over the seam: PhysicsLoop::Step is one ControlCycle over MujocoHardware. Stepped
// beside a copy driven by the physics loop's sequence written out by hand (mj_step1, gravity
// compensation, the controllers when due, mj_step2), with the same actions running, the two
// states stay bit for bit the same.
TEST(TwinHardwareTest, ThePhysicsLoopStepsAsTheHandWrittenSequence) {
  const twin::Cell& cell = testing::SharedCell(0.02);
  testing::Twin seam(cell), by_hand(cell);
  for (testing::Twin* twin : {&seam, &by_hand}) {
    ASSERT_TRUE(twin->manager->Start(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator},
                                     twin->loop.time()));
    ASSERT_TRUE(twin->manager->Start(
        Agent::kBaxterRight, {ActionKind::kApproach, Target::kInspection}, twin->loop.time()));
  }
  const mjModel& m = *by_hand.model;
  mjData* d = by_hand.loop.data();
  // 3 s of simulated time at the cell's timestep: the base is still moving at the end
  const long steps = std::lround(3.0 / m.opt.timestep);
  for (long step = 0; step < steps; ++step) {
    ASSERT_TRUE(seam.loop.Step());
    mj_step1(&m, d);
    for (const int dof : cell.gravity_compensated_dofs()) d->qfrc_applied[dof] = d->qfrc_bias[dof];
    by_hand.loop.controllers().UpdateIfDue(m, d);
    mj_step2(&m, d);
  }
  const mjData& a = *seam.loop.data();
  EXPECT_EQ(a.time, d->time);
  EXPECT_EQ(0, std::memcmp(a.qpos, d->qpos, sizeof(mjtNum) * static_cast<size_t>(m.nq)));
  EXPECT_EQ(0, std::memcmp(a.qvel, d->qvel, sizeof(mjtNum) * static_cast<size_t>(m.nv)));
  EXPECT_EQ(0, std::memcmp(a.ctrl, d->ctrl, sizeof(mjtNum) * static_cast<size_t>(m.nu)));
  // and the robots did move (the comparison is not of two resting states)
  EXPECT_GT(std::abs(a.qvel[seam.base_x]) + std::abs(a.qvel[seam.base_y]), 0.01);
}

}  // namespace
}  // namespace conchrc::control
