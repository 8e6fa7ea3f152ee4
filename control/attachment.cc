#include "control/attachment.h"

namespace conchrc::control {

bool IsWeld(const mjModel& model, int weld) {
  return weld >= 0 && weld < model.neq && model.eq_type[weld] == mjEQ_WELD &&
         model.eq_obj1id[weld] >= 0 && model.eq_obj2id[weld] >= 0;
}

bool Attach(mjModel* model, const mjData& data, int weld) {
  if (model == nullptr || !IsWeld(*model, weld)) return false;
  const int b1 = model->eq_obj1id[weld];
  const int b2 = model->eq_obj2id[weld];
  mjtNum* eq = model->eq_data + mjNEQDATA * weld;

  // anchor at the object's origin; relpos = R1^T (x2 - x1): the object's origin in the holder's
  // frame
  eq[kWeldAnchor + 0] = eq[kWeldAnchor + 1] = eq[kWeldAnchor + 2] = 0;
  mjtNum delta[3];
  mju_sub3(delta, data.xpos + 3 * b2, data.xpos + 3 * b1);
  mju_rotVecMatT(eq + kWeldRelPos, delta, data.xmat + 9 * b1);

  // relquat = q1^-1 q2: the object's orientation in the holder's frame
  mjtNum q1_inverse[4];
  mju_negQuat(q1_inverse, data.xquat + 4 * b1);
  mju_mulQuat(eq + kWeldRelQuat, q1_inverse, data.xquat + 4 * b2);
  mju_normalize4(eq + kWeldRelQuat);
  eq[kWeldTorqueScale] = 1;
  model->eq_active[weld] = 1;
  return true;
}

bool Detach(mjModel* model, int weld) {
  if (model == nullptr || !IsWeld(*model, weld)) return false;
  model->eq_active[weld] = 0;
  return true;
}

bool IsAttached(const mjModel& model, int weld) {
  return IsWeld(model, weld) && model.eq_active[weld] != 0;
}

int DetachObject(mjModel* model, int object_body) {
  if (model == nullptr) return 0;
  int count = 0;
  for (int i = 0; i < model->neq; ++i) {
    if (IsWeld(*model, i) && model->eq_obj2id[i] == object_body && model->eq_active[i]) {
      model->eq_active[i] = 0;
      ++count;
    }
  }
  return count;
}

}  // namespace conchrc::control
