#include "control/gripper_controller.h"

#include <gtest/gtest.h>

#include <memory>

#include "control/controller_manager.h"
#include "control/finger_contact.h"
#include "tests/control/control_test_util.h"
#include "tests/control/test_models.h"
#include "tests/mujoco_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

class GripperTest : public conchrc::testing::MujocoTest {
 protected:
  void Load(double object_y) {
    model_ = twin::LoadModelFromString(control::testing::GripperMjcf(object_y));
    data_ = twin::MakeData(*model_, 0);
    manager_ = std::make_unique<ControllerManager>(*model_, 0.004);
    GripperControllerConfig config;
    config.actuators = {"a_left", "a_right"};
    config.finger_bodies = {"left_finger", "right_finger"};
    gripper_ = &manager_->Add(std::make_unique<GripperController>(config), *model_, *data_);
  }
  testing::RunStats Run(double timeout) {
    return testing::RunUntilFinished(manager_.get(), 0, *model_, data_.get(), gripper_->group(),
                                     timeout);
  }
  double Finger(int i) const { return data_->qpos[gripper_->group().qpos_address(i)]; }
  int Body(const char* name) const { return mj_name2id(model_.get(), mjOBJ_BODY, name); }

  twin::MjModelPtr model_;
  twin::MjDataPtr data_;
  std::unique_ptr<ControllerManager> manager_;
  GripperController* gripper_ = nullptr;
};

TEST_F(GripperTest, ClosesOnAnObjectWithBothFingersInContact) {
  Load(0.0);
  EXPECT_EQ(FingerContact(*model_, *data_, gripper_->finger_body_ids(), Body("object")),
            ContactState::kNone);
  gripper_->Close(Body("object"));
  const auto stats = Run(2.0);
  EXPECT_EQ(stats.result.status, Status::kDone);
  EXPECT_EQ(gripper_->contact(), ContactState::kAllFingers);
  // the fingers stopped on the 30 mm cube (inner faces 8.5 mm + q from the centre), not closed
  EXPECT_NEAR(Finger(0), 0.0065, 0.001);
  EXPECT_NEAR(Finger(1), 0.0065, 0.001);
  EXPECT_LE(stats.max_range_excess, 1e-4);
  // another body is not the grasped one
  EXPECT_EQ(FingerContact(*model_, *data_, gripper_->finger_body_ids(), Body("elsewhere")),
            ContactState::kNone);

  gripper_->Open();
  const auto opened = Run(2.0);
  EXPECT_EQ(opened.result.status, Status::kDone);
  EXPECT_NEAR(Finger(0), 0.020833, 0.0006);
  mj_forward(model_.get(), data_.get());
  EXPECT_EQ(FingerContact(*model_, *data_, gripper_->finger_body_ids(), Body("object")),
            ContactState::kNone);
}

TEST_F(GripperTest, ClosesFullyWhenThereIsNothingToGrasp) {
  Load(0.5);  // the cube is half a metre away: closing on empty air
  gripper_->Close(Body("object"));
  const auto stats = Run(2.0);
  EXPECT_EQ(stats.result.status, Status::kDone);
  EXPECT_EQ(gripper_->contact(), ContactState::kNone);
  EXPECT_NEAR(Finger(0), 0.0, 0.001);
  EXPECT_NEAR(Finger(1), 0.0, 0.001);
}

TEST_F(GripperTest, ReportsAOneFingerContactAsIncomplete) {
  Load(0.012);  // the cube sits off-centre: only the left finger reaches it
  gripper_->Close(Body("object"));
  const auto stats = Run(2.0);
  EXPECT_EQ(stats.result.status, Status::kDone);
  EXPECT_EQ(gripper_->contact(), ContactState::kSomeFingers);
  EXPECT_EQ(CountFingersInContact(*model_, *data_, gripper_->finger_body_ids(), Body("object")), 1);
}

}  // namespace
}  // namespace conchrc::control
