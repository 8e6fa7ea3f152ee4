// The twin's physics loop: one mjData stepped on simulated time, with the cell's gravity
// compensation and the controllers running inside the step.
//
// Each step is one cycle of control::ControlCycle over the twin's hardware, MujocoHardware
// (control/hardware_interface.h: the seam the real robots' mirror implements too): its Read is
// mj_step1 (positions and velocities, so kinematics and qfrc_bias are current), then gravity
// compensation (qfrc_applied = qfrc_bias on the compensated dofs, as Baxter's firmware and the
// youBot driver do); then the controllers when a control tick is due (else their Substep); its
// Write is mj_step2 (the servos take ctrl). The loop owns its mjData; one thread drives it. It
// never throws inside Step: MuJoCo warnings are collected, Step returns false once one was
// raised, and warnings() names them.
#ifndef CONCHRC_TWIN_PHYSICS_LOOP_H_
#define CONCHRC_TWIN_PHYSICS_LOOP_H_

#include <mujoco/mujoco.h>

#include <string>

#include "control/controller_manager.h"
#include "control/hardware_interface.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"

namespace conchrc::twin {

// MuJoCo's physics as the robots' hardware (see the file comment). Takes ctrl, not exported
// commands. Keeps a reference to the cell (its gravity-compensated dofs).
class MujocoHardware final : public control::HardwareInterface {
 public:
  explicit MujocoHardware(const Cell& cell) : cell_(cell) {}
  // mj_step1, then gravity compensation.
  control::ReadStatus Read(const mjModel& model, mjData* data) override;
  // mj_step2; false once MuJoCo raised a warning (warnings() names them).
  bool Write(const mjModel& model, mjData* data, const control::CycleCommands& commands) override;
  bool takes_exported_commands() const override { return false; }
  const std::string& warnings() const { return warnings_; }

 private:
  const Cell& cell_;
  std::string warnings_;
};

class PhysicsLoop {
 public:
  // Starts at the cell's `home` keyframe. `control_period` [s] is a positive multiple of the
  // cell's timestep (ControllerConfigError otherwise).
  PhysicsLoop(const Cell& cell, double control_period = 0.01);
  PhysicsLoop(const PhysicsLoop&) = delete;
  PhysicsLoop& operator=(const PhysicsLoop&) = delete;

  // Advances one physics step. Returns false once MuJoCo has raised a warning (the state is
  // then suspect: the caller stops and reports warnings()).
  bool Step();

  // Steps until simulated time has advanced by `seconds` or a warning stops it.
  bool StepFor(double seconds);

  // The loop's own copy of the cell's model: grasps switch welds through mjModel::eq_active
  // and eq_data (MuJoCo 2.2.2), which must not touch the shared, immutable Cell. Like
  // Cell::model(), its object textures are 8x8 stand-ins: render the loop's data with
  // cell().render_model(), which brings the full images.
  const mjModel& model() const { return *model_; }
  mjModel* mutable_model() { return model_.get(); }
  mjData* data() { return data_.get(); }
  const mjData& data() const { return *data_; }
  const Cell& cell() const { return cell_; }
  control::ControllerManager& controllers() { return controllers_; }
  double time() const { return data_->time; }
  long long steps() const { return steps_; }

  // MuJoCo warnings raised so far ("" if none), e.g. "mjWARN_BADQACC x1".
  const std::string& warnings() const { return hardware_.warnings(); }

 private:
  const Cell& cell_;
  MjModelPtr model_;
  MjDataPtr data_;
  control::ControllerManager controllers_;
  MujocoHardware hardware_;
  control::ControlCycle cycle_;
  long long steps_ = 0;
};

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_PHYSICS_LOOP_H_
