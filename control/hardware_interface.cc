#include "control/hardware_interface.h"

#include <algorithm>

namespace conchrc::control {

ControlCycle::ControlCycle(const mjModel& model, ControllerManager* controllers,
                           HardwareInterface* hardware)
    : controllers_(controllers), hardware_(hardware), commands_(static_cast<size_t>(model.nu)) {
  if (controllers_ == nullptr || hardware_ == nullptr) {
    throw ControllerConfigError(
        "control cycle: a controller manager and a hardware interface "
        "are required");
  }
}

bool ControlCycle::Run(const mjModel& model, mjData* data) {
  last_read_ = hardware_->Read(model, data);
  last_tick_ = false;
  if (last_read_ == ReadStatus::kFailed) return false;
  CycleCommands cycle;
  cycle.read = last_read_;
  if (last_read_ == ReadStatus::kOk) {
    double period = 0.0;  // the manager's
    if (hardware_->cycle_is_control_period()) {
      // The period the tick commands is the cycles' own: a robot carries out a velocity command
      // until the next one, and references integrated over a fixed period while the cycles came
      // every 1.5-2 periods (a loaded machine, wall-time jitter) moved at 50-70 % of their
      // command. The time since the last tick, within [1, kMaxPeriods] periods (a longer hold-up
      // is an exception the mirror's position correction settles).
      const double nominal = controllers_->control_period();
      period = nominal;
      if (last_tick_time_ >= 0.0 && data->time > last_tick_time_) {
        period = std::clamp(data->time - last_tick_time_, nominal, kMaxPeriods * nominal);
      }
    }
    last_tick_ = controllers_->UpdateIfDue(model, data, period);
    if (last_tick_) last_tick_time_ = data->time;
    if (last_tick_ && hardware_->cycle_is_control_period()) {
      // the references to the period's end (what the Substeps of the period do, less their
      // guard of a measurement that does not change within the period)
      for (int c = 0; c < controllers_->size(); ++c) {
        controllers_->controller(c).FinishPeriod(model, data);
      }
    }
    if (last_tick_ && hardware_->takes_exported_commands()) {
      std::fill(commands_.begin(), commands_.end(), ActuatorCommand{});
      controllers_->ExportCommands(commands_);
      cycle.actuators = commands_;
    }
  }
  if (last_read_ != ReadStatus::kOk) last_tick_time_ = -1.0;  // no period across a pause
  cycle.tick = last_tick_;
  return hardware_->Write(model, data, cycle);
}

}  // namespace conchrc::control
