// Holonomic base control for the youBot: drive the planar pose (x, y, yaw) to a goal.
//
// The base is the usual simulation shortcut for a mecanum platform: joints base_x (slide along
// world x), base_y (slide along world y) and base_theta (hinge about world z), each driven by a
// position servo (see servo_group.h for why servos with an integrated reference). The pose is in
// joint coordinates, which are the world pose of the base when the base body sits at the world
// origin with zero joints (the twin's cell places it so; otherwise add the body's offset).
//
// Each step: error from the predicted rest pose (q_ref - static offset) to the goal, yaw wrapped
// to (-pi, pi]; one rate for (x, y, yaw) so the base moves on a straight line while turning
// evenly and both arrive together (ProfileSpeed: cruise, braking, proportional tail); the
// command is scaled as a whole so the planar speed stays under linear_speed_limit (norm of
// (vx, vy), not per axis) and the yaw rate under angular_speed_limit, and to a ramp; then
// integrated into the servo references.
#ifndef CONCHRC_CONTROL_BASE_CONTROLLER_H_
#define CONCHRC_CONTROL_BASE_CONTROLLER_H_

#include <mujoco/mujoco.h>

#include <span>
#include <string>
#include <vector>

#include "control/controller.h"
#include "control/servo_group.h"
#include "control/stall_detector.h"
#include "control/velocity_limits.h"

namespace conchrc::control {

struct BaseControllerConfig {
  std::string name = "base";
  // Exactly three position servos, in this order: base_x, base_y, base_theta.
  std::vector<std::string> actuators;
  // The paper's limits: 0.4 m/s planar, 0.3 rad/s yaw. > 0.
  double linear_speed_limit = kBaseLinearSpeedLimit;
  double angular_speed_limit = kBaseAngularSpeedLimit;
  // Fraction of the limits the reference may use, (0, 1] (servo tracking headroom).
  double speed_margin = 0.95;
  // Speed governor (GovernorScale on the planar speed and the yaw rate, each over its limit), at
  // every control tick and physics step: threshold in [speed_margin, 1], gain >= 0.
  double governor_threshold = 0.97;
  double governor_gain = 2.0;
  // Time from rest to full speed, s, > 0.
  double ramp_time = 0.3;
  // Braking decelerations, m/s^2 and rad/s^2, > 0.
  double linear_deceleration = 0.8;
  double angular_deceleration = 0.8;
  // Proportional gain of the final approach, 1/s, > 0 (gain * control period < 1).
  double gain = 20.0;
  // Completion: measured position (m) and yaw (rad) errors, > 0, and speeds (m/s, rad/s).
  double position_tolerance = 0.003;
  double yaw_tolerance = 0.5 * 3.14159265358979323846 / 180.0;
  double settle_speed = 0.01;
  // Failure: seconds of simulated time without the error improving, > 0.
  double stall_time = 2.0;
};

class BaseController final : public Controller {
 public:
  // Throws ControllerConfigError on an invalid option.
  explicit BaseController(BaseControllerConfig config);

  std::string_view name() const override { return config_.name; }
  std::span<const std::string> claimed_actuators() const override { return config_.actuators; }
  void Start(const mjModel& model, const mjData& data) override;
  UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) override;
  void Substep(const mjModel& model, mjData* data) override;
  void FinishPeriod(const mjModel& /*model*/, mjData* data) override { group_.Finish(data); }
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const override {
    group_.ExportCommands(by_actuator);
  }

  // Goal pose in joint coordinates: x, y (m), yaw (rad, any value: the base turns the short
  // way). Non-finite values make the next Update fail with kInvalidGoal. Does not allocate.
  void SetGoal(double x, double y, double yaw);
  void Hold();

  const ServoGroup& group() const { return group_; }
  // Measured errors at the last Update, m and rad.
  double position_error() const { return position_error_; }
  double yaw_error() const { return yaw_error_; }

 private:
  // The governor's scale for the command (vx, vy, w) given the measured joint velocities and the
  // command the servos have been following.
  double Governor(double vx, double vy, double w, const GroupVector& measured,
                  const GroupVector& previous) const;

  BaseControllerConfig config_;
  ServoGroup group_;
  bool moving_ = false;
  bool goal_valid_ = true;
  bool failed_ = false;
  bool governed_ = false;  // the governor slowed the command since the last tick
  double goal_[3] = {0.0, 0.0, 0.0};
  double speed_fraction_ = 0.0;
  StallDetector stall_;
  double position_error_ = 0.0;
  double yaw_error_ = 0.0;
};

// Wraps an angle to (-pi, pi].
double WrapAngle(double angle);

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_BASE_CONTROLLER_H_
