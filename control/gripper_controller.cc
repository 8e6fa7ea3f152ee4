#include "control/gripper_controller.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace conchrc::control {
namespace {

void Require(bool ok, const GripperControllerConfig& config, const char* what) {
  if (!ok) {
    throw ControllerConfigError("gripper controller '" + config.name + "': option " + what);
  }
}

}  // namespace

GripperController::GripperController(GripperControllerConfig config) : config_(std::move(config)) {
  const GripperControllerConfig& c = config_;
  Require(!c.actuators.empty() && c.actuators.size() <= static_cast<size_t>(kMaxGroupJoints), c,
          "actuators must name 1 to 8 finger servos");
  Require(c.finger_bodies.size() == c.actuators.size(), c,
          "finger_bodies must name one body per actuator");
  Require(std::isfinite(c.open_position) && std::isfinite(c.closed_position) &&
              c.open_position != c.closed_position,
          c, "open_position and closed_position must be finite and differ");
  Require(c.closing_speed > 0.0, c, "closing_speed must be > 0");
  Require(c.settle_speed > 0.0 && c.settle_time >= 0.0, c,
          "settle_speed must be > 0 and settle_time >= 0");
  Require(c.position_tolerance > 0.0, c, "position_tolerance must be > 0");
}

void GripperController::Start(const mjModel& model, const mjData& data) {
  group_.Resolve(model, config_.actuators, config_.name);
  finger_count_ = config_.finger_bodies.size();
  for (size_t i = 0; i < finger_count_; ++i) {
    const int id = mj_name2id(&model, mjOBJ_BODY, config_.finger_bodies[i].c_str());
    if (id < 0) {
      throw ControllerConfigError("gripper controller '" + config_.name + "': no body named '" +
                                  config_.finger_bodies[i] + "'");
    }
    finger_ids_[i] = id;
  }
  group_.HoldCurrent(data);
  mode_ = Mode::kHold;
  object_ = -1;
  contact_ = ContactState::kNone;
}

void GripperController::Close(int object_body) {
  mode_ = Mode::kClose;
  object_ = object_body;
  still_since_ = -1.0;
}

void GripperController::Open() {
  mode_ = Mode::kOpen;
  still_since_ = -1.0;
}

UpdateResult GripperController::Update(double t, double dt, const mjModel& model, mjData* data) {
  contact_ = FingerContact(model, *data, finger_body_ids(), object_);
  if (mode_ == Mode::kHold) {
    group_.Write(data);
    return {Status::kDone, FailureReason::kNone};
  }
  const double target = mode_ == Mode::kClose ? config_.closed_position : config_.open_position;
  // move every reference towards the target at the closing speed
  GroupVector reference = group_.reference();
  bool arrived = true;
  const double step = config_.closing_speed * dt;
  for (int i = 0; i < group_.size(); ++i) {
    const double error = target - reference[i];
    reference[i] += std::clamp(error, -step, step);
    arrived = arrived && std::abs(target - reference[i]) < 1e-12;
  }
  group_.SetReference(reference);
  group_.Write(data);

  GroupVector q, qvel;
  group_.Positions(*data, &q);
  group_.Velocities(*data, &qvel);
  const bool still = qvel.cwiseAbs().maxCoeff() < config_.settle_speed;
  if (!arrived || !still) {
    still_since_ = -1.0;
    return {Status::kRunning, FailureReason::kNone};
  }
  if (still_since_ < 0.0) still_since_ = t;
  if (mode_ == Mode::kOpen) {
    const double error = (q.array() - target).abs().maxCoeff();
    if (error > config_.position_tolerance) return {Status::kRunning, FailureReason::kNone};
  }
  if (t - still_since_ + 1e-12 < config_.settle_time)
    return {Status::kRunning, FailureReason::kNone};
  return {Status::kDone, FailureReason::kNone};
}

}  // namespace conchrc::control
