// An mjData for kinematic computations that leave nothing behind between uses, shared by the
// controllers of one thread that never use it at the same time.
//
// The arm controllers' inverse kinematics (resolved_rate.h) copies the whole qpos of the world
// it solves in into the scratch and then runs mj_kinematics and mj_comPos, reading only what
// those compute from qpos (site poses, Jacobians): nothing a use reads was left by an earlier
// one, so controllers may share one scratch as long as their uses do not overlap. A controller's
// Update runs its inverse kinematics to the end before it returns, and the controllers of a
// ControllerManager, of every ExecutionManager and of a Predictor are updated one after another
// on the thread that owns the twin, so one scratch serves all of them (the default run made
// nine, one per arm controller in each of three execution managers: about 3-4 MB resident each,
// the njmax-sized constraint arrays zeroed by mj_makeData; docs/benchmarks.md).
// The data has no constraint rows and no contacts (njmax = nconmax = 0): for the kinematic
// functions only (mj_kinematics, mj_comPos, mj_jac*), never mj_forward, mj_collision or a step.
// Not thread-safe: one scratch per thread.
#ifndef CONCHRC_CONTROL_KINEMATICS_SCRATCH_H_
#define CONCHRC_CONTROL_KINEMATICS_SCRATCH_H_

#include <mujoco/mujoco.h>

#include <memory>

#include "control/mujoco_ptr.h"

namespace conchrc::control {

class KinematicsScratch {
 public:
  // Makes the data for `model` (and every model of its layout: the same sizes) without
  // constraint rows or contacts. Throws
  // std::runtime_error when MuJoCo cannot allocate it.
  explicit KinematicsScratch(const mjModel& model);

  // Whether `model` has the layout the scratch was made for (every size a kinematic pass and a
  // site Jacobian read: joints, dofs, bodies, sites, mocap bodies, geoms).
  bool Fits(const mjModel& model) const;

  mjData* data() { return data_.get(); }

 private:
  int nq_, nv_, njnt_, nbody_, nsite_, nmocap_, ngeom_;
  MjDataPtr data_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_KINEMATICS_SCRATCH_H_
