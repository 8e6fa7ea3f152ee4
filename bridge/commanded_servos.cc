#include "bridge/commanded_servos.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace conchrc::bridge {

CommandedServos::CommandedServos(std::string name, std::vector<std::string> actuators,
                                 std::vector<double> max_velocity, double command_timeout)
    : name_(std::move(name)),
      actuators_(std::move(actuators)),
      max_velocity_(std::move(max_velocity)),
      command_timeout_(command_timeout) {
  if (actuators_.empty() || static_cast<int>(actuators_.size()) > control::kMaxGroupJoints ||
      max_velocity_.size() != actuators_.size() || !(command_timeout_ > 0.0)) {
    throw control::ControllerConfigError(
        name_ + ": expected 1 to " + std::to_string(control::kMaxGroupJoints) +
        " actuators, a positive velocity limit for each and a positive command timeout");
  }
  for (const double limit : max_velocity_) {
    if (!(limit > 0.0) || !std::isfinite(limit)) {
      throw control::ControllerConfigError(name_ + ": velocity limits must be finite and > 0");
    }
  }
}

void CommandedServos::Start(const mjModel& model, const mjData& data) {
  group_.Resolve(model, actuators_, name_);
  group_.HoldCurrent(data);
  commands_ = {};
}

int CommandedServos::IndexOf(std::string_view actuator_name) const {
  for (std::size_t i = 0; i < actuators_.size(); ++i) {
    if (actuators_[i] == actuator_name) return static_cast<int>(i);
  }
  return -1;
}

bool CommandedServos::CommandVelocity(int i, double velocity, double now) {
  if (i < 0 || i >= size() || !std::isfinite(velocity)) return false;
  commands_[static_cast<std::size_t>(i)] = {Mode::kVelocity, velocity, 0.0, now};
  return true;
}

bool CommandedServos::CommandPosition(int i, double target, double speed, double now) {
  if (i < 0 || i >= size() || !std::isfinite(target) || !std::isfinite(speed) || speed < 0.0) {
    return false;
  }
  commands_[static_cast<std::size_t>(i)] = {Mode::kPosition, target, speed, now};
  return true;
}

void CommandedServos::Stop(int i) {
  if (i >= 0 && i < size()) commands_[static_cast<std::size_t>(i)] = {};
}

void CommandedServos::StopAll() { commands_ = {}; }

control::UpdateResult CommandedServos::Update(double t, double dt, const mjModel& /*model*/,
                                              mjData* data) {
  // Where each joint comes to rest for its present reference: the reference less the servo's
  // static offset under the present load (gravity), as the base controller reads it. Position
  // targets and joint ranges are about that position, not about the servo reference.
  control::GroupVector offset(group_.size());
  group_.StaticOffset(*data, &offset);
  const control::GroupVector rest = group_.reference() - offset;
  control::GroupVector q(group_.size());
  group_.Positions(*data, &q);
  // displacement over the coming period: the velocity ramps from the present one over `ramp`,
  // then holds (control::ServoGroup::Integrate)
  const double ramp = std::min(dt, control::kVelocityRampTime);
  const double hold = dt - ramp / 2.0;
  control::GroupVector velocity(group_.size());
  for (int i = 0; i < group_.size(); ++i) {
    const Command& command = commands_[static_cast<std::size_t>(i)];
    const double limit = max_velocity_[static_cast<std::size_t>(i)];
    const double carried = group_.velocity()(i) * ramp / 2.0;
    double v = 0.0;
    if (command.mode == Mode::kVelocity && t - command.stamp <= command_timeout_) {
      v = std::clamp(command.value, -limit, limit);
    } else if (command.mode == Mode::kPosition) {
      const double speed = std::min(command.speed, limit);
      v = std::clamp((command.value - rest(i) - carried) / hold, -speed, speed);
      // A joint held short of its target (fingers on an object) squeezes with the servo's force
      // at most at its range's end, as the twin's own gripper controller and the robots' position
      // loops do: the reference stops at the range instead of winding on past it (it took as
      // long to come back: a youBot gripper squeezing for 30 s then took over 60 s to open).
      const double reference = group_.reference()(i);
      v = std::clamp(v, (group_.lower(i) - reference) / dt, (group_.upper(i) - reference) / dt);
    }
    // the joint stays inside its range (a real robot's joint limits)
    const double upper = (group_.upper(i) - rest(i) - carried) / hold;
    const double lower = (group_.lower(i) - rest(i) - carried) / hold;
    if (v > upper) v = std::max(std::min(v, upper), -limit);
    if (v < lower) v = std::min(std::max(v, lower), limit);
    // at the range the limit's constraint force enters the static offset and the rest estimate
    // falls short: the measured position decides there
    if (q(i) >= group_.upper(i)) v = std::min(v, 0.0);
    if (q(i) <= group_.lower(i)) v = std::max(v, 0.0);
    velocity(i) = v;
  }
  group_.Integrate(velocity, dt);
  group_.Write(data);
  return {};
}

}  // namespace conchrc::bridge
