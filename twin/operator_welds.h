// The operator's hands and the cell's objects: the weld equalities that attach an object to a
// hand (MuJoCo 2.2.2 keeps eq_active in mjModel) and the objects' contact bitmasks.
#ifndef CONCHRC_TWIN_OPERATOR_WELDS_H_
#define CONCHRC_TWIN_OPERATOR_WELDS_H_

#include <mujoco/mujoco.h>

#include <array>

#include "twin/cell.h"

namespace conchrc::twin {

// The operator's weld switchboard: how Take and PutDown attach an object to a hand and release
// it. The cell's welds live in the model (MuJoCo 2.2.2 keeps eq_active in mjModel), so the
// caller passes the model the loop steps, mutable, or leaves it null (then Take, PutDown,
// PutIntoBox and Fetch are rejected).
struct OperatorWelds {
  static constexpr int kMaxObjects = 32;
  mjModel* model = nullptr;
  // weld equality id per [side][object] (Cell::WeldId of the hand site), -1 if none
  std::array<std::array<int, kMaxObjects>, 2> weld{};
  std::array<int, kMaxObjects> object_body{};
  // the objects' contact bitmasks as the cell declares them (restored when a hand lets go)
  std::array<int, kMaxObjects> object_contype{}, object_conaffinity{};
  int objects = 0;
};

// The welds of the cell's operator hands. `model` is the model the physics loop steps (the
// cell's, which the caller owns mutably). Throws std::invalid_argument for more than
// kMaxObjects objects.
OperatorWelds MakeOperatorWelds(const Cell& cell, mjModel* model);

// Makes object `object` collide as the cell declares it (`collides`) or with nothing (held: the
// operator's body is a ghost to the physics). Precondition: welds.model, object < welds.objects.
void SetObjectCollides(const OperatorWelds& welds, int object, bool collides);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_WELDS_H_
