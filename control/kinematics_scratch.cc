#include "control/kinematics_scratch.h"

#include <stdexcept>

namespace conchrc::control {

KinematicsScratch::KinematicsScratch(const mjModel& model)
    : nq_(model.nq),
      nv_(model.nv),
      njnt_(model.njnt),
      nbody_(model.nbody),
      nsite_(model.nsite),
      nmocap_(model.nmocap),
      ngeom_(model.ngeom),
      data_(mj_makeData(&model)) {
  if (!data_) throw std::runtime_error("kinematics scratch: mj_makeData failed");
}

bool KinematicsScratch::Fits(const mjModel& model) const {
  return model.nq == nq_ && model.nv == nv_ && model.njnt == njnt_ && model.nbody == nbody_ &&
         model.nsite == nsite_ && model.nmocap == nmocap_ && model.ngeom == ngeom_;
}

}  // namespace conchrc::control
