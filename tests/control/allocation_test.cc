// The control loop does not allocate: counted with the replaced allocation functions of
// allocation_counter.cc around many steps of the manager with each controller running.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>

#include "control/base_controller.h"
#include "control/controller_manager.h"
#include "control/gripper_controller.h"
#include "control/resolved_rate.h"
#include "control/site_kinematics.h"
#include "tests/control/allocation_counter.h"
#include "tests/control/cell_fixture.h"
#include "tests/control/control_test_util.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"
#include "twin/physics_loop.h"

namespace conchrc::control {
namespace {

using AllocationTest = conchrc::testing::MujocoTest;
using testing::ScopedAllocationCounter;

TEST_F(AllocationTest, CounterSeesAllocations) {
  CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER();
  ScopedAllocationCounter counter;
  // volatile pointers: the compiler may not elide an allocation whose address is observed
  int* volatile p = new int(3);
  delete p;
  void* volatile raw = std::malloc(16);
  std::free(raw);
  EXPECT_EQ(counter.count(), 2);
}

TEST_F(AllocationTest, ArmControlLoopDoesNotAllocate) {
  CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER();
  auto model = twin::LoadModelFromString(control::testing::kBaxterArmMjcf);
  auto data = twin::MakeData(*model, 0);
  ControllerManager manager(*model, 0.004);
  ArmControllerConfig config;
  config.actuators.assign(control::testing::kBaxterActuators.begin(),
                          control::testing::kBaxterActuators.end());
  config.site = "ee";
  auto& arm = manager.Add(std::make_unique<ArmController>(config), *model, *data);
  const SitePose here = GetSitePose(*data, arm.site());
  Eigen::VectorXd joints(7);
  joints << 0.3, -0.3, 0.2, 1.0, -0.2, 0.8, 0.3;
  long allocations = 0;
  {
    ScopedAllocationCounter counter;
    arm.SetPoseGoal(here.position + Eigen::Vector3d(0.1, -0.1, 0.05), here.rotation);
    for (int i = 0; i < 500; ++i) manager.Step(*model, data.get());
    arm.SetJointGoal(joints);
    for (int i = 0; i < 500; ++i) manager.Step(*model, data.get());
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(manager.last_result(0).status, Status::kRunning);  // still moving: the loop was busy
}

TEST_F(AllocationTest, BaseAndGripperLoopsDoNotAllocate) {
  CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER();
  auto base_model = twin::LoadModelFromString(control::testing::kBaseMjcf);
  auto base_data = twin::MakeData(*base_model);
  ControllerManager base_manager(*base_model, 0.004);
  BaseControllerConfig base_config;
  base_config.actuators.assign(control::testing::kBaseActuators.begin(),
                               control::testing::kBaseActuators.end());
  auto& base =
      base_manager.Add(std::make_unique<BaseController>(base_config), *base_model, *base_data);

  auto gripper_model = twin::LoadModelFromString(control::testing::GripperMjcf(0.0));
  auto gripper_data = twin::MakeData(*gripper_model, 0);
  ControllerManager gripper_manager(*gripper_model, 0.004);
  GripperControllerConfig gripper_config;
  gripper_config.actuators = {"a_left", "a_right"};
  gripper_config.finger_bodies = {"left_finger", "right_finger"};
  auto& gripper = gripper_manager.Add(std::make_unique<GripperController>(gripper_config),
                                      *gripper_model, *gripper_data);
  const int object = mj_name2id(gripper_model.get(), mjOBJ_BODY, "object");

  long allocations = 0;
  {
    ScopedAllocationCounter counter;
    base.SetGoal(1.0, -0.5, 1.0);
    gripper.Close(object);
    for (int i = 0; i < 500; ++i) {
      base_manager.Step(*base_model, base_data.get());
      gripper_manager.Step(*gripper_model, gripper_data.get());
    }
    allocations = counter.count();
  }
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(gripper.contact(), ContactState::kAllFingers);  // contacts were being examined
}

// The twin's own loop (twin::PhysicsLoop over the cell: gravity compensation, control ticks and
// the servo substeps between them) with both Baxter arms, the youBot arm and the base all moving
// at once: no allocation in 2 s of simulated time, pose goals (with their inverse kinematics),
// a joint goal and a base goal included.
TEST_F(AllocationTest, CellArmsAndBaseMovingTogetherDoNotAllocate) {
  CONCHRC_SKIP_WITHOUT_ALLOCATION_COUNTER();
  const twin::Cell& cell = testing::SharedCell(0.02);
  twin::PhysicsLoop loop(cell);
  const mjModel& model = loop.model();
  std::vector<ArmController*> arms;
  for (const testing::CellArmNames& names : testing::CellArms()) {
    ArmControllerConfig config;
    config.name = names.label;
    config.actuators = names.actuators;
    config.site = names.site;
    arms.push_back(
        &loop.controllers().Add(std::make_unique<ArmController>(config), model, *loop.data()));
  }
  BaseControllerConfig base_config;
  base_config.actuators = testing::CellBaseActuators();
  auto& base =
      loop.controllers().Add(std::make_unique<BaseController>(base_config), model, *loop.data());
  // goals prepared before counting: 8 cm / 5 cm offsets of the present sites, a joint goal
  std::vector<SitePose> goals;
  for (ArmController* arm : arms) {
    SitePose goal = GetSitePose(*loop.data(), arm->site());
    goal.position += Eigen::Vector3d(0.08, 0.0, -0.05);
    goals.push_back(goal);
  }
  Eigen::VectorXd youbot_joints(arms[2]->group().size());
  for (int i = 0; i < youbot_joints.size(); ++i) {
    youbot_joints[i] = loop.data()->qpos[arms[2]->group().qpos_address(i)] + 0.3;
  }
  const ServoGroup& base_group = base.group();
  const double bx = loop.data()->qpos[base_group.qpos_address(0)];
  const double by = loop.data()->qpos[base_group.qpos_address(1)];
  // 1 s of simulated time per goal at the cell's timestep (the base is still under way after 2 s)
  const long steps_per_second = std::lround(1.0 / model.opt.timestep);
  long allocations = 0;
  bool stepped = true;
  {
    ScopedAllocationCounter counter;
    arms[0]->SetPoseGoal(goals[0].position, goals[0].rotation);
    arms[1]->SetPoseGoal(goals[1].position, goals[1].rotation, PoseMotion::kStraightLine);
    arms[2]->SetJointGoal(youbot_joints);
    base.SetGoal(bx + 0.8, by - 0.4, 1.0);
    for (long i = 0; i < steps_per_second && stepped; ++i) stepped = loop.Step();
    arms[2]->SetPoseGoal(goals[2].position, goals[2].rotation);
    for (long i = 0; i < steps_per_second && stepped; ++i) stepped = loop.Step();
    allocations = counter.count();
  }
  ASSERT_TRUE(stepped) << loop.warnings();
  EXPECT_EQ(allocations, 0);
  // still moving at the end: the loop was busy (arm controllers 0..2, base 3)
  int running = 0;
  for (int i = 0; i < 4; ++i) {
    running += loop.controllers().last_result(i).status == Status::kRunning ? 1 : 0;
  }
  EXPECT_GE(running, 1);
  EXPECT_EQ(loop.controllers().last_result(3).status, Status::kRunning);
}

}  // namespace
}  // namespace conchrc::control
