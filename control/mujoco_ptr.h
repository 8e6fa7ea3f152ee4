// Owning pointers for MuJoCo's model and data. control is the lowest module that holds MuJoCo
// handles (the predictor's tiers, the kinematics scratch); twin/mujoco_handles.h names the same
// types for the twin's code.
#ifndef CONCHRC_CONTROL_MUJOCO_PTR_H_
#define CONCHRC_CONTROL_MUJOCO_PTR_H_

#include <mujoco/mujoco.h>

#include <memory>

namespace conchrc::control {

struct MjModelDeleter {
  void operator()(mjModel* model) const { mj_deleteModel(model); }
};
struct MjDataDeleter {
  void operator()(mjData* data) const { mj_deleteData(data); }
};
using MjModelPtr = std::unique_ptr<mjModel, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData, MjDataDeleter>;

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_MUJOCO_PTR_H_
