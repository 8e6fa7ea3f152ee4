// The end-of-run audit: where every object ended (a box, or left with the operator) and why
// that is wrong when it is, one `object_final` event per object. Also the question the
// operator's final check asks of the cell: which box an object lies in.
#ifndef CONCHRC_APP_SCENARIO_RUN_AUDIT_H_
#define CONCHRC_APP_SCENARIO_RUN_AUDIT_H_

#include <mujoco/mujoco.h>

#include <string>

#include "app/scenario/operator_agent.h"
#include "twin/cell.h"

namespace conchrc::app {

// The name of the cell's box (twin::BoxConfig::name) object `index` lies in, from its body's
// world position in `data` (kinematics current); "" when it is in none.
std::string BoxHolding(const twin::Cell& cell, const mjData& data, int index);

// One `object_final` event per object of `cell`: its label, where it is ("faulty_box",
// "non_faulty_box", or "operator" when in no box) and why that is wrong ("" when it is not:
// in the right box, or an na object in either).
void AuditObjects(const twin::Cell& cell, const mjData& data, const EventFn& event);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_RUN_AUDIT_H_
