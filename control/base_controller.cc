#include "control/base_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

namespace conchrc::control {
namespace {

void Require(bool ok, const BaseControllerConfig& config, const char* what) {
  if (!ok) {
    throw ControllerConfigError("base controller '" + config.name + "': option " + what);
  }
}

}  // namespace

double WrapAngle(double angle) {
  double wrapped = std::remainder(angle, 2.0 * std::numbers::pi);
  if (wrapped <= -std::numbers::pi) wrapped += 2.0 * std::numbers::pi;
  return wrapped;
}

BaseController::BaseController(BaseControllerConfig config) : config_(std::move(config)) {
  const BaseControllerConfig& c = config_;
  Require(c.actuators.size() == 3, c, "actuators must name 3 servos: base_x, base_y, base_theta");
  Require(c.linear_speed_limit > 0.0 && c.angular_speed_limit > 0.0, c, "speed limits must be > 0");
  Require(c.speed_margin > 0.0 && c.speed_margin <= 1.0, c, "speed_margin must be in (0, 1]");
  Require(c.ramp_time > 0.0, c, "ramp_time must be > 0");
  Require(c.governor_threshold >= c.speed_margin && c.governor_threshold <= 1.0, c,
          "governor_threshold must be in [speed_margin, 1]");
  Require(c.governor_gain >= 0.0, c, "governor_gain must be >= 0");
  Require(c.linear_deceleration > 0.0 && c.angular_deceleration > 0.0, c,
          "decelerations must be > 0");
  Require(c.gain > 0.0, c, "gain must be > 0");
  Require(c.position_tolerance > 0.0 && c.yaw_tolerance > 0.0 && c.settle_speed > 0.0, c,
          "tolerances and settle_speed must be > 0");
  Require(c.stall_time > 0.0, c, "stall_time must be > 0");
}

void BaseController::Start(const mjModel& model, const mjData& data) {
  group_.Resolve(model, config_.actuators, config_.name);
  for (int i = 0; i < 3; ++i) {
    const int expected = i < 2 ? mjJNT_SLIDE : mjJNT_HINGE;
    if (model.jnt_type[group_.joint(i)] != expected) {
      throw ControllerConfigError("base controller '" + config_.name + "': actuator '" +
                                  config_.actuators[static_cast<size_t>(i)] + "' must drive a " +
                                  (i < 2 ? "slide" : "hinge") + " joint");
    }
  }
  group_.HoldCurrent(data);
  Hold();
}

void BaseController::SetGoal(double x, double y, double yaw) {
  goal_[0] = x;
  goal_[1] = y;
  goal_[2] = yaw;
  goal_valid_ = std::isfinite(x) && std::isfinite(y) && std::isfinite(yaw);
  moving_ = true;
  failed_ = false;
  stall_.Restart();
}

void BaseController::Hold() {
  moving_ = false;
  goal_valid_ = true;
  failed_ = false;
  speed_fraction_ = 0.0;
}

double BaseController::Governor(double vx, double vy, double w, const GroupVector& measured,
                                const GroupVector& previous) const {
  // GovernorScale on (planar speed, yaw rate), each over its limit; the measured planar speed
  // counts whole (not only along the command), the yaw rate along the command's sign
  const double lv = config_.linear_speed_limit;
  const double lw = config_.angular_speed_limit;
  const double sign = w >= 0.0 ? 1.0 : -1.0;
  const Eigen::Vector2d command(std::hypot(vx, vy) / lv, std::abs(w) / lw);
  const Eigen::Vector2d now(std::hypot(measured[0], measured[1]) / lv, sign * measured[2] / lw);
  const Eigen::Vector2d before(std::hypot(previous[0], previous[1]) / lv, sign * previous[2] / lw);
  return GovernorScale(command, now, before, config_.governor_threshold, config_.governor_gain);
}

void BaseController::Substep(const mjModel& /*model*/, mjData* data) {
  // the governor at the physics rate, as the arm's
  if (moving_ && !failed_ && goal_valid_) {
    GroupVector qvel;
    group_.Velocities(*data, &qvel);
    const GroupVector& v = group_.velocity();
    const double s = Governor(v[0], v[1], v[2], qvel, v);
    if (s < 1.0) {
      group_.ScaleVelocity(s);
      speed_fraction_ *= s;
      governed_ = true;
    }
  }
  group_.Advance(data);
}

UpdateResult BaseController::Update(double t, double dt, const mjModel& /*model*/, mjData* data) {
  if (!goal_valid_) {
    group_.StopVelocity();
    group_.Write(data);
    return {Status::kFailed, FailureReason::kInvalidGoal};
  }
  if (failed_ || !moving_) {
    group_.StopVelocity();
    group_.Write(data);
    return failed_ ? UpdateResult{Status::kFailed, FailureReason::kStalled}
                   : UpdateResult{Status::kDone, FailureReason::kNone};
  }
  GroupVector q, qvel, offset;
  group_.Positions(*data, &q);
  group_.Velocities(*data, &qvel);
  group_.StaticOffset(*data, &offset);
  const GroupVector rest = group_.reference() - offset;

  // error from the predicted rest pose; the yaw error takes the short way round
  const double ex = goal_[0] - rest[0];
  const double ey = goal_[1] - rest[1];
  const double eyaw = WrapAngle(goal_[2] - rest[2]);
  position_error_ = std::hypot(goal_[0] - q[0], goal_[1] - q[1]);
  yaw_error_ = std::abs(WrapAngle(goal_[2] - q[2]));

  const double limit_v = config_.linear_speed_limit * config_.speed_margin;
  const double limit_w = config_.angular_speed_limit * config_.speed_margin;
  double rate = config_.gain;
  const double d = std::hypot(ex, ey);
  if (d > 1e-12) {
    rate = std::min(rate, ProfileSpeed(d, limit_v, config_.linear_deceleration, config_.gain) / d);
  }
  if (std::abs(eyaw) > 1e-12) {
    rate = std::min(
        rate, ProfileSpeed(std::abs(eyaw), limit_w, config_.angular_deceleration, config_.gain) /
                  std::abs(eyaw));
  }
  double vx = rate * ex;
  double vy = rate * ey;
  double w = rate * eyaw;
  // the planar and yaw limits and the acceleration ramp, as a whole (no speeding up again right
  // after the governor slowed the base down), then the governor on the measured speeds
  double scale = RampedLimitScale(std::max(std::hypot(vx, vy) / limit_v, std::abs(w) / limit_w),
                                  speed_fraction_, governed_ ? 0.0 : dt / config_.ramp_time);
  governed_ = false;
  scale *= Governor(scale * vx, scale * vy, scale * w, qvel, group_.velocity());
  vx *= scale;
  vy *= scale;
  w *= scale;
  speed_fraction_ = std::max(std::hypot(vx, vy) / limit_v, std::abs(w) / limit_w);
  GroupVector command(3);
  command << vx, vy, w;
  group_.Integrate(command, dt);
  group_.Write(data);

  const bool settled = std::hypot(qvel[0], qvel[1]) < config_.settle_speed &&
                       std::abs(qvel[2]) < config_.settle_speed;
  if (position_error_ <= config_.position_tolerance && yaw_error_ <= config_.yaw_tolerance &&
      settled) {
    stall_.Restart();
    return {Status::kDone, FailureReason::kNone};
  }
  const double error = position_error_ + 0.1 * yaw_error_;
  if (stall_.Stalled(t, error, config_.stall_time)) {
    failed_ = true;
    return {Status::kFailed, FailureReason::kStalled};
  }
  return {Status::kRunning, FailureReason::kNone};
}

}  // namespace conchrc::control
