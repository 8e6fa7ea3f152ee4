// The control loop does not allocate: counted with the replaced allocation functions of
// allocation_counter.cc around many steps of the manager with each controller running.
#include <gtest/gtest.h>

#include <memory>

#include "control/base_controller.h"
#include "control/controller_manager.h"
#include "control/gripper_controller.h"
#include "control/resolved_rate.h"
#include "control/site_kinematics.h"
#include "tests/control/allocation_counter.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

using AllocationTest = conchrc::testing::MujocoTest;
using testing::ScopedAllocationCounter;

TEST_F(AllocationTest, CounterSeesAllocations) {
  ScopedAllocationCounter counter;
  // volatile pointers: the compiler may not elide an allocation whose address is observed
  int* volatile p = new int(3);
  delete p;
  void* volatile raw = std::malloc(16);
  std::free(raw);
  EXPECT_EQ(counter.count(), 2);
}

TEST_F(AllocationTest, ArmControlLoopDoesNotAllocate) {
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

}  // namespace
}  // namespace conchrc::control
