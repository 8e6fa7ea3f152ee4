#include "twin/physics_loop.h"

#include "twin/mujoco_hooks.h"

namespace conchrc::twin {

PhysicsLoop::PhysicsLoop(const Cell& cell, double control_period)
    : cell_(cell),
      model_(mj_copyModel(nullptr, &cell.model())),
      data_(MakeData(*model_, cell.home_key())),
      controllers_(*model_, control_period) {}

bool PhysicsLoop::Step() {
  if (!warnings_.empty()) return false;
  const mjModel& m = *model_;
  mjData* d = data_.get();
  mj_step1(&m, d);
  for (const int dof : cell_.gravity_compensated_dofs()) d->qfrc_applied[dof] = d->qfrc_bias[dof];
  controllers_.UpdateIfDue(m, d);
  mj_step2(&m, d);
  ++steps_;
  bool warned = false;
  for (int i = 0; i < mjNWARNING; ++i) warned = warned || d->warning[i].number > 0;
  if (warned) {
    // Only now, off the hot path, build the message.
    warnings_ = DescribeWarnings(*d);
    return false;
  }
  return true;
}

bool PhysicsLoop::StepFor(double seconds) {
  const double end = data_->time + seconds - 0.5 * model_->opt.timestep;
  while (data_->time < end) {
    if (!Step()) return false;
  }
  return true;
}

}  // namespace conchrc::twin
