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
    last_tick_ = controllers_->UpdateIfDue(model, data);
    if (last_tick_ && hardware_->cycle_is_control_period()) {
      // (what UpdateIfDue does at the physics steps between ticks)
      for (int i = 1; i < controllers_->decimation(); ++i) {
        for (int c = 0; c < controllers_->size(); ++c) {
          controllers_->controller(c).Substep(model, data);
        }
      }
    }
    if (last_tick_ && hardware_->takes_exported_commands()) {
      std::fill(commands_.begin(), commands_.end(), ActuatorCommand{});
      controllers_->ExportCommands(commands_);
      cycle.actuators = commands_;
    }
  }
  cycle.tick = last_tick_;
  return hardware_->Write(model, data, cycle);
}

}  // namespace conchrc::control
