#include "control/controller_manager.h"

#include <cmath>
#include <string>

namespace conchrc::control {

ControllerManager::ControllerManager(const mjModel& model, double control_period)
    : control_period_(control_period), decimation_(1), owner_(static_cast<size_t>(model.nu), -1) {
  const double ts = model.opt.timestep;
  if (!(control_period > 0.0) || !std::isfinite(control_period)) {
    throw ControllerConfigError("controller manager: control period must be positive, got " +
                                std::to_string(control_period));
  }
  const double ratio = control_period / ts;
  const double rounded = std::round(ratio);
  if (rounded < 1.0 || std::abs(ratio - rounded) > 1e-6 * ratio) {
    throw ControllerConfigError(
        "controller manager: control period " + std::to_string(control_period) +
        " s is not an integer multiple of the physics timestep " + std::to_string(ts) + " s");
  }
  decimation_ = static_cast<int>(rounded);
  control_period_ = decimation_ * ts;
}

void ControllerManager::AddController(std::unique_ptr<Controller> controller, const mjModel& model,
                                      const mjData& data) {
  if (static_cast<int>(owner_.size()) != model.nu) {
    throw ControllerConfigError("controller manager: model has " + std::to_string(model.nu) +
                                " actuators, the manager was made for " +
                                std::to_string(owner_.size()));
  }
  const int index = static_cast<int>(controllers_.size());
  std::vector<int> ids;
  for (const std::string& name : controller->claimed_actuators()) {
    const int id = mj_name2id(&model, mjOBJ_ACTUATOR, name.c_str());
    if (id < 0) {
      throw ControllerConfigError("controller '" + std::string(controller->name()) +
                                  "': no actuator named '" + name + "' in the model");
    }
    const int owner = owner_[static_cast<size_t>(id)];
    if (owner >= 0) {
      throw ControllerConfigError("controller '" + std::string(controller->name()) +
                                  "' claims actuator '" + name + "', already claimed by '" +
                                  std::string(controllers_[static_cast<size_t>(owner)]->name()) +
                                  "'");
    }
    for (int other : ids) {
      if (other == id) {
        throw ControllerConfigError("controller '" + std::string(controller->name()) +
                                    "' claims actuator '" + name + "' twice");
      }
    }
    ids.push_back(id);
  }
  controller->Start(model, data);
  for (int id : ids) owner_[static_cast<size_t>(id)] = index;
  controllers_.push_back(std::move(controller));
  results_.push_back(UpdateResult{});
}

bool ControllerManager::UpdateIfDue(const mjModel& model, mjData* data, double period) {
  const double half_step = 0.5 * model.opt.timestep;
  // a reset (time going back) or the first call restarts the tick clock
  if (next_tick_ < 0.0 || data->time + half_step < next_tick_ - control_period_) {
    next_tick_ = data->time;
  }
  if (data->time + half_step < next_tick_) {
    for (const std::unique_ptr<Controller>& controller : controllers_) {
      controller->Substep(model, data);
    }
    return false;
  }
  next_tick_ += control_period_;
  mj_kinematics(&model, data);
  mj_comPos(&model, data);
  const double dt = period > 0.0 ? period : control_period_;
  for (size_t i = 0; i < controllers_.size(); ++i) {
    results_[i] = controllers_[i]->Update(data->time, dt, model, data);
  }
  return true;
}

void ControllerManager::ExportCommands(std::span<ActuatorCommand> by_actuator) const {
  for (const std::unique_ptr<Controller>& controller : controllers_) {
    controller->ExportCommands(by_actuator);
  }
}

void ControllerManager::Step(const mjModel& model, mjData* data) {
  UpdateIfDue(model, data);
  mj_step(&model, data);
}

}  // namespace conchrc::control
