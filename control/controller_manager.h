// Runs a set of controllers inside the physics loop at a fixed control rate on simulated time.
//
// The physics steps at model.opt.timestep; the controllers run every `decimation` steps (the
// control period is an integer multiple of the timestep). Before they run, the manager brings
// data's kinematics up to date with data->qpos (mj_kinematics, mj_comPos), because after
// mj_step the positions of xpos/xmat are those of the state before the integration. At the
// physics steps between ticks each controller's Substep moves its servo references on.
// Two controllers claiming one actuator is refused when the second is added.
#ifndef CONCHRC_CONTROL_CONTROLLER_MANAGER_H_
#define CONCHRC_CONTROL_CONTROLLER_MANAGER_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <span>
#include <vector>

#include "control/controller.h"

namespace conchrc::control {

class ControllerManager {
 public:
  // `control_period` (s) must be a positive integer multiple of model.opt.timestep (to 1e-6
  // relative), else ControllerConfigError.
  ControllerManager(const mjModel& model, double control_period);
  ControllerManager(const ControllerManager&) = delete;
  ControllerManager& operator=(const ControllerManager&) = delete;

  // Resolves the controller's claimed actuators, refuses (ControllerConfigError naming both
  // controllers and the actuator) an actuator already claimed by a registered controller or an
  // unknown name, then calls Start(model, data). Returns the controller for goal setting; the
  // manager owns it. Allocates (not for use inside the loop).
  template <typename T>
  T& Add(std::unique_ptr<T> controller, const mjModel& model, const mjData& data) {
    T& ref = *controller;
    AddController(std::unique_ptr<Controller>(std::move(controller)), model, data);
    return ref;
  }

  // Runs the controllers if a control tick is due at data->time, then one mj_step.
  void Step(const mjModel& model, mjData* data);

  // Runs the controllers if a tick is due (for callers that step the physics themselves, once
  // per physics step, before mj_step), else their Substep. Returns whether they ran. Does not
  // allocate. `period` > 0: the length of the control period the tick commands, instead of
  // control_period() (hardware whose cycle is a whole period and whose cycles come late:
  // ControlCycle passes the time since its last tick).
  bool UpdateIfDue(const mjModel& model, mjData* data, double period = 0.0);

  // Every controller's command of the last update (Controller::ExportCommands) into
  // by_actuator, indexed by actuator id (model.nu entries; the others left as they are). For
  // hardware that takes joint velocities or positions (hardware_interface.h). Does not allocate.
  void ExportCommands(std::span<ActuatorCommand> by_actuator) const;

  int size() const { return static_cast<int>(controllers_.size()); }
  Controller& controller(int i) { return *controllers_[static_cast<size_t>(i)]; }
  // The result of controller i's last update (kDone before the first).
  UpdateResult last_result(int i) const { return results_[static_cast<size_t>(i)]; }
  double control_period() const { return control_period_; }
  int decimation() const { return decimation_; }

 private:
  void AddController(std::unique_ptr<Controller> controller, const mjModel& model,
                     const mjData& data);

  double control_period_;
  int decimation_;
  double next_tick_ = -1.0;  // simulated time of the next tick; < 0: at the next call
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::vector<UpdateResult> results_;
  std::vector<int> owner_;  // per actuator id: index of the claiming controller, or -1
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_CONTROLLER_MANAGER_H_
