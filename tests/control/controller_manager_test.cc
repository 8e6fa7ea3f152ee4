#include "control/controller_manager.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "control/resolved_rate.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

using ::testing::HasSubstr;

// Records the times and periods it is updated at; claims the actuators it is given.
class RecordingController final : public Controller {
 public:
  RecordingController(std::string name, std::vector<std::string> actuators)
      : name_(std::move(name)), actuators_(std::move(actuators)) {
    times.reserve(1000);
  }
  std::string_view name() const override { return name_; }
  std::span<const std::string> claimed_actuators() const override { return actuators_; }
  void Start(const mjModel&, const mjData&) override { started = true; }
  UpdateResult Update(double t, double dt, const mjModel&, mjData*) override {
    times.push_back(t);
    period = dt;
    return {Status::kRunning, FailureReason::kNone};
  }
  bool started = false;
  std::vector<double> times;
  double period = 0.0;

 private:
  std::string name_;
  std::vector<std::string> actuators_;
};

class ControllerManagerTest : public conchrc::testing::MujocoTest {
 protected:
  void SetUp() override {
    MujocoTest::SetUp();
    model_ = twin::LoadModelFromString(control::testing::kBaxterArmMjcf);
    data_ = twin::MakeData(*model_, 0);
  }
  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
};

TEST_F(ControllerManagerTest, RefusesTwoControllersClaimingOneActuator) {
  ControllerManager manager(*model_, 0.004);
  manager.Add(
      std::make_unique<RecordingController>("shoulder", std::vector<std::string>{"a_s0", "a_s1"}),
      *model_, *data_);
  auto second =
      std::make_unique<RecordingController>("elbow", std::vector<std::string>{"a_e0", "a_s1"});
  RecordingController* raw = second.get();
  try {
    manager.Add(std::move(second), *model_, *data_);
    FAIL() << "expected ControllerConfigError";
  } catch (const ControllerConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("a_s1"));
    EXPECT_THAT(error.what(), HasSubstr("shoulder"));
    EXPECT_THAT(error.what(), HasSubstr("elbow"));
  }
  (void)raw;
  EXPECT_EQ(manager.size(), 1);
  // a controller on the remaining actuators is fine
  manager.Add(std::make_unique<RecordingController>("elbow", std::vector<std::string>{"a_e0"}),
              *model_, *data_);
  EXPECT_EQ(manager.size(), 2);
}

TEST_F(ControllerManagerTest, RefusesConflictingArmControllers) {
  ControllerManager manager(*model_, 0.004);
  ArmControllerConfig config;
  config.actuators.assign(control::testing::kBaxterActuators.begin(),
                          control::testing::kBaxterActuators.end());
  config.site = "ee";
  config.name = "left_arm";
  manager.Add(std::make_unique<ArmController>(config), *model_, *data_);
  config.name = "left_arm_joints";
  EXPECT_THROW(manager.Add(std::make_unique<ArmController>(config), *model_, *data_),
               ControllerConfigError);
}

TEST_F(ControllerManagerTest, RefusesUnknownActuatorsAndDoubleClaims) {
  ControllerManager manager(*model_, 0.004);
  EXPECT_THROW(manager.Add(std::make_unique<RecordingController>(
                               "x", std::vector<std::string>{"no_such_actuator"}),
                           *model_, *data_),
               ControllerConfigError);
  EXPECT_THROW(manager.Add(std::make_unique<RecordingController>(
                               "y", std::vector<std::string>{"a_s0", "a_s0"}),
                           *model_, *data_),
               ControllerConfigError);
  EXPECT_EQ(manager.size(), 0);
}

TEST_F(ControllerManagerTest, RunsAtTheControlRateOnSimulatedTime) {
  ControllerManager manager(*model_, 0.008);  // physics 2 ms: every 4th step
  EXPECT_EQ(manager.decimation(), 4);
  auto& recorder =
      manager.Add(std::make_unique<RecordingController>("r", std::vector<std::string>{"a_s0"}),
                  *model_, *data_);
  EXPECT_TRUE(recorder.started);
  for (int i = 0; i < 100; ++i) manager.Step(*model_, data_.get());
  ASSERT_EQ(recorder.times.size(), 25u);
  EXPECT_DOUBLE_EQ(recorder.period, 0.008);
  for (size_t i = 0; i < recorder.times.size(); ++i) {
    EXPECT_NEAR(recorder.times[i], 0.008 * static_cast<double>(i), 1e-9);
  }
  EXPECT_EQ(manager.last_result(0).status, Status::kRunning);
}

TEST_F(ControllerManagerTest, RejectsAPeriodThatIsNotAMultipleOfTheTimestep) {
  EXPECT_THROW(ControllerManager(*model_, 0.003), ControllerConfigError);
  EXPECT_THROW(ControllerManager(*model_, 0.0), ControllerConfigError);
  EXPECT_THROW(ControllerManager(*model_, 0.001), ControllerConfigError);
}

TEST_F(ControllerManagerTest, ArmControllerRejectsANonServoActuator) {
  auto model = twin::LoadModelFromString(R"(
<mujoco>
  <worldbody>
    <body><joint name="j" axis="0 0 1"/><geom size="0.1" mass="1"/><site name="ee"/></body>
  </worldbody>
  <actuator><motor name="m" joint="j"/></actuator>
</mujoco>)");
  auto data = twin::MakeData(*model);
  ArmControllerConfig config;
  config.actuators = {"m"};
  config.site = "ee";
  ArmController arm(config);
  try {
    arm.Start(*model, *data);
    FAIL() << "expected ControllerConfigError";
  } catch (const ControllerConfigError& error) {
    EXPECT_THAT(error.what(), HasSubstr("not a position servo"));
  }
  config.actuators = {"missing"};
  ArmController missing(config);
  EXPECT_THROW(missing.Start(*model, *data), ControllerConfigError);
}

}  // namespace
}  // namespace conchrc::control
