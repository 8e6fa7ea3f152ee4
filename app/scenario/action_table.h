// The scenario's typed action table: every action of the loaded AND/OR graphs resolved once, at
// load time, into who performs it and how. A robot agent's action becomes a control::Agent and a
// control::ActionRequest (what the execution manager runs); an operator's action becomes an
// OperatorAction (what the operator agent performs: app/scenario/operator_agent.h). The flags
// the scenario needs travel with the action, so nothing downstream compares action names.
//
// The graph's vocabulary (models/graphs/inspection.yaml, inspection_sequential.yaml) lives here
// and only here: "approach camera" of baxter_right is an approach of the inspection point,
// "take object" in the arc "hand over" is the operator taking it from the youBot, and so on.
// A graph naming an action nothing in the cell can perform is refused when the table is built.
#ifndef CONCHRC_APP_SCENARIO_ACTION_TABLE_H_
#define CONCHRC_APP_SCENARIO_ACTION_TABLE_H_

#include <optional>
#include <string_view>
#include <vector>

#include "control/execution_manager.h"
#include "perception/defect_inspector.h"
#include "planning/model.h"

namespace conchrc::app {

// What the operator does for a planner action (the simulated operator turns each into
// behaviours of the body: app/scenario/simulated_operator.cc).
enum class OperatorAction {
  kPickUpGesture,   // "pick up gesture": announce the pick-up to the youBot (HAR)
  kTakeFromYoubot,  // "take object" of the arc "hand over": from the youBot's gripper
  kPutDown,         // "put down": the object on the table for Baxter, then the put-down gesture
  kFetch,           // "fetch object", "fetch dropped object": from the floor by the youBot
  kTakeAtStation,   // "take object" (from Baxter's gripper), "take from table"
  kInspectByHand,   // "inspect by hand"
  kPutIntoBox,      // "put into box": the operator's own assessment picks the box
  kFinalCheck,      // "final check": looks into the boxes, corrects a misplaced object
};
std::string_view ToString(OperatorAction action);

// One way of performing an action: by one of its allowed agents.
struct Performance {
  planning::AgentId agent = planning::kNone;
  bool human = false;
  // robots (human == false): the agent and the request, its object filled in at start
  control::Agent robot = control::Agent::kBaxterLeft;
  control::ActionRequest request;
  // the operator (human == true)
  OperatorAction behaviour = OperatorAction::kPickUpGesture;
};

struct ActionEntry {
  std::vector<Performance> performances;  // parallel to planning::Action::agents
  // The operator takes an object with it: with both hands full it costs more (the planner
  // then suggests putting something down first).
  bool needs_free_hand = false;
  // Baxter's inspection before the camera ("check object status"): the inspection station
  // takes the views and reads the object's label when it ends done.
  bool inspection = false;
  // Impossible in its instance once the youBot has dropped the object ("move to operator",
  // "pick up gesture", "open gripper"): the operator picks it up from the floor instead.
  bool blocked_after_drop = false;
};

class ActionTable {
 public:
  // Resolves every action of `model` for every agent allowed to perform it, and the choice
  // arcs "classified <label>". Throws planning::GraphError (a std::invalid_argument; what():
  // "FILE:LINE: ...", the line of the arc listing the action) naming the action, its arc and the
  // agent when nothing in the cell performs it, and for a "classified ..." arc whose label the
  // inspector does not give. Allocates.
  static ActionTable Build(const planning::Model& model);

  const ActionEntry& entry(planning::ActionId action) const;
  // How `agent` performs `action`; aborts when `agent` is not one of its allowed agents.
  const Performance& performance(planning::ActionId action, planning::AgentId agent) const;
  // The label whose reading solves choice arc `arc`, or nullopt for an arc no reading solves.
  std::optional<perception::InspectionLabel> classified_as(planning::ArcId arc) const;

 private:
  std::vector<ActionEntry> actions_;                                 // by ActionId
  std::vector<std::optional<perception::InspectionLabel>> choices_;  // by ArcId
};

// The robot request a graph action name stands for when `agent` performs it (the object is
// filled in at start); nullopt for a name the agent cannot do. Exposed for the tests.
std::optional<control::ActionRequest> RobotRequestFor(control::Agent agent,
                                                      std::string_view action);
// The operator behaviour a graph action name stands for in arc `arc`; nullopt for none.
std::optional<OperatorAction> OperatorActionFor(std::string_view action, std::string_view arc);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_ACTION_TABLE_H_
