#include "twin/physics_loop.h"

#include "twin/mujoco_hooks.h"

namespace conchrc::twin {

control::ReadStatus MujocoHardware::Read(const mjModel& model, mjData* data) {
  mj_step1(&model, data);
  for (const int dof : cell_.gravity_compensated_dofs()) {
    data->qfrc_applied[dof] = data->qfrc_bias[dof];
  }
  return control::ReadStatus::kOk;
}

bool MujocoHardware::Write(const mjModel& model, mjData* data,
                           const control::CycleCommands& /*commands*/) {
  mj_step2(&model, data);
  bool warned = false;
  for (int i = 0; i < mjNWARNING; ++i) warned = warned || data->warning[i].number > 0;
  if (warned) {
    // Only now, off the hot path, build the message.
    warnings_ = DescribeWarnings(*data);
    return false;
  }
  return true;
}

PhysicsLoop::PhysicsLoop(const Cell& cell, double control_period)
    : cell_(cell),
      model_(mj_copyModel(nullptr, &cell.model())),
      data_(MakeData(*model_, cell.home_key())),
      controllers_(*model_, control_period),
      hardware_(cell),
      cycle_(*model_, &controllers_, &hardware_) {}

bool PhysicsLoop::Step() {
  if (!hardware_.warnings().empty()) return false;
  const bool ok = cycle_.Run(*model_, data_.get());
  ++steps_;
  return ok;
}

bool PhysicsLoop::StepFor(double seconds) {
  const double end = data_->time + seconds - 0.5 * model_->opt.timestep;
  while (data_->time < end) {
    if (!Step()) return false;
  }
  return true;
}

}  // namespace conchrc::twin
