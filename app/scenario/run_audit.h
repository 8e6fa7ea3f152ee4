// The end-of-run audit: where every object ended (a box, a robot's gripper, the operator's hand,
// or loose on the table, the floor or elsewhere) and why that is wrong when it is, one
// `object_final` event per object. Also the question the operator's final check asks of the cell:
// which box an object lies in.
#ifndef CONCHRC_APP_SCENARIO_RUN_AUDIT_H_
#define CONCHRC_APP_SCENARIO_RUN_AUDIT_H_

#include <mujoco/mujoco.h>

#include <string>
#include <vector>

#include "app/scenario/operator_agent.h"
#include "twin/cell.h"

namespace conchrc::app {

// The name of the cell's box (twin::BoxConfig::name) object `index` lies in, from its body's
// world position in `data` (kinematics current); "" when it is in none.
std::string BoxHolding(const twin::Cell& cell, const mjData& data, int index);

// Who holds object `index` in `model` (the model the loop steps: MuJoCo 2.2.2 keeps the welds'
// eq_active there): the robot agent whose gripper site's weld is active ("baxter_left",
// "baxter_right", "youbot_arm", from the cell's controller names), "operator" for an operator's
// hand, "" when nothing holds it.
std::string Holder(const twin::Cell& cell, const mjModel& model, int index);

// One `object_final` event per object of `cell`, from `model` (welds) and `data` (kinematics
// current): its label, `where` it is and `why` that is wrong ("" when it is not: in the right
// box, or an na object in either). `where`: "faulty_box" or "non_faulty_box" (lying in it); the
// holder's name (Holder: a robot agent or "operator") when held and in no box; else "floor"
// (its centre below 0.1 m), "table" (above the table's footprint and top) or "elsewhere" (off
// the floor on something else: a youBot dropped it onto its own base). Returns each wrong
// object's "object <index> <why>", in index order (empty when every object is where it belongs).
std::vector<std::string> AuditObjects(const twin::Cell& cell, const mjModel& model,
                                      const mjData& data, const EventFn& event);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_RUN_AUDIT_H_
