// Open/close control of a parallel gripper with prismatic fingers (Baxter's electric gripper:
// two fingers, each 0 .. 0.020833 m; the youBot's: 0 .. 0.0115 m; robot-facts.md).
//
// Each finger is a position servo on its slide joint. Closing moves every finger's reference
// towards `closed_position` at `closing_speed`; a finger that meets the object stops there while
// its reference goes on to the closed position, so the servo squeezes with kp * (q - closed).
// The motion is done when the references have arrived and every finger has stopped: either on
// the object (contact) or fully closed. After each update contact() tells whether every finger
// touches the object given to Close (both fingers, for a grasp to count). Opening moves the
// references to `open_position` and is done when the fingers are there.
#ifndef CONCHRC_CONTROL_GRIPPER_CONTROLLER_H_
#define CONCHRC_CONTROL_GRIPPER_CONTROLLER_H_

#include <mujoco/mujoco.h>

#include <array>
#include <span>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/finger_contact.h"
#include "control/servo_group.h"

namespace conchrc::control {

struct GripperControllerConfig {
  std::string name = "gripper";
  // One position servo per finger (slide joints), and the finger bodies in the same order.
  std::vector<std::string> actuators;
  std::vector<std::string> finger_bodies;
  // Finger joint positions when open and when closed, m (the same for every finger: mirrored
  // fingers have mirrored joint axes). Baxter: open 0.020833, closed 0; must differ.
  double open_position = 0.020833;
  double closed_position = 0.0;
  // Reference speed of each finger, m/s, > 0.
  double closing_speed = 0.05;
  // A finger counts as stopped below this speed, m/s, > 0, for settle_time s, >= 0.
  double settle_speed = 0.002;
  double settle_time = 0.05;
  // Open is done within this distance of open_position, m, > 0.
  double position_tolerance = 0.0005;
};

class GripperController final : public Controller {
 public:
  // Throws ControllerConfigError on invalid options.
  explicit GripperController(GripperControllerConfig config);

  std::string_view name() const override { return config_.name; }
  std::span<const std::string> claimed_actuators() const override { return config_.actuators; }
  // Resolves actuators and finger bodies (ControllerConfigError for unknown names).
  void Start(const mjModel& model, const mjData& data) override;
  UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) override;
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const override {
    group_.ExportCommands(by_actuator);
  }

  // Closes on `object_body` (a body id, or -1 for no object: contact() then stays kNone).
  void Close(int object_body);
  void Open();

  // Finger contact with the object of the last Close, as of the last Update.
  ContactState contact() const { return contact_; }
  std::span<const int> finger_body_ids() const { return {finger_ids_.data(), finger_count_}; }
  const ServoGroup& group() const { return group_; }

 private:
  enum class Mode { kHold, kOpen, kClose };
  GripperControllerConfig config_;
  ServoGroup group_;
  std::array<int, kMaxGroupJoints> finger_ids_{};
  size_t finger_count_ = 0;
  Mode mode_ = Mode::kHold;
  int object_ = -1;
  double still_since_ = -1.0;  // simulated time since which every finger is stopped; < 0: moving
  ContactState contact_ = ContactState::kNone;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_GRIPPER_CONTROLLER_H_
