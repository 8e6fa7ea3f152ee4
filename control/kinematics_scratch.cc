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
      ngeom_(model.ngeom) {
  // mj_makeData sizes the data's arrays by the model's sizes, the constraint rows (efc_*, the
  // largest: efc_AR alone is njmax^2 doubles) by njmax and the contacts by nconmax, and zeroes
  // them all: 3.75 MB for the cell (njmax 480), 0.16 MB without rows or contacts. A shallow copy
  // of the model with those two sizes zero makes such data (mj_makeData only reads the model;
  // the copy's arrays are the model's own and are never freed through it).
  mjModel sizes = model;
  sizes.njmax = 0;
  sizes.nconmax = 0;
  data_.reset(mj_makeData(&sizes));
  if (!data_) throw std::runtime_error("kinematics scratch: mj_makeData failed");
}

bool KinematicsScratch::Fits(const mjModel& model) const {
  return model.nq == nq_ && model.nv == nv_ && model.njnt == njnt_ && model.nbody == nbody_ &&
         model.nsite == nsite_ && model.nmocap == nmocap_ && model.ngeom == ngeom_;
}

}  // namespace conchrc::control
