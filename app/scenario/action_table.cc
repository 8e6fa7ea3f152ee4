#include "app/scenario/action_table.h"

#include <cstdio>
#include <cstdlib>
#include <string>

namespace conchrc::app {
namespace {

using control::ActionKind;
using control::ActionRequest;
using control::Agent;
using control::Target;

// A broken invariant of the caller (an id from another model, an agent the action does not
// allow): abort with the condition's text.
void Check(bool condition, const char* what) {
  if (!condition) {
    std::fprintf(stderr, "conchrc::app: action table: invariant failed: %s\n", what);
    std::abort();
  }
}

// The labels the inspector reads, as the graphs' choice arcs spell them ("classified non
// faulty").
std::optional<perception::InspectionLabel> LabelOfChoice(std::string_view arc) {
  constexpr std::string_view kPrefix = "classified ";
  if (!arc.starts_with(kPrefix)) return std::nullopt;
  const std::string_view label = arc.substr(kPrefix.size());
  if (label == "faulty") return perception::InspectionLabel::kFaulty;
  if (label == "non faulty") return perception::InspectionLabel::kNonFaulty;
  if (label == "na") return perception::InspectionLabel::kNa;
  return std::nullopt;
}

}  // namespace

std::string_view ToString(OperatorAction action) {
  switch (action) {
    case OperatorAction::kPickUpGesture:
      return "pick_up_gesture";
    case OperatorAction::kTakeFromYoubot:
      return "take_from_youbot";
    case OperatorAction::kPutDown:
      return "put_down";
    case OperatorAction::kFetch:
      return "fetch";
    case OperatorAction::kTakeAtStation:
      return "take_at_station";
    case OperatorAction::kInspectByHand:
      return "inspect_by_hand";
    case OperatorAction::kPutIntoBox:
      return "put_into_box";
    case OperatorAction::kFinalCheck:
      return "final_check";
  }
  return "?";
}

std::optional<ActionRequest> RobotRequestFor(Agent agent, std::string_view action) {
  const bool youbot_arm = agent == Agent::kYoubotArm;
  auto make = [](ActionKind kind, Target target) {
    return std::optional<ActionRequest>(ActionRequest{kind, target, -1});
  };
  if (action == "stop") return make(ActionKind::kStop, Target::kNone);
  if (agent == Agent::kYoubotBase) {
    if (action == "move to object") return make(ActionKind::kMoveTo, Target::kObject);
    if (action == "move to operator") return make(ActionKind::kMoveTo, Target::kOperator);
    return std::nullopt;
  }
  // the arms
  if (action == "grasp" || action == "left grasp" || action == "right grasp") {
    return make(ActionKind::kGrasp, Target::kObject);
  }
  if (action == "ungrasp" || action == "right ungrasp" || action == "left ungrasp" ||
      action == "open gripper" || action == "release") {
    return make(ActionKind::kUngrasp, Target::kNone);
  }
  if (action == "hold on") return make(ActionKind::kHoldOn, Target::kNone);
  if (action == "approach object" || action == "approach") {
    return make(ActionKind::kApproach, Target::kObject);
  }
  if (action == "approach operator") return make(ActionKind::kApproach, Target::kOperator);
  if (youbot_arm) {
    if (action == "carry") return make(ActionKind::kApproach, Target::kCarry);
    return std::nullopt;
  }
  if (action == "approach camera") return make(ActionKind::kApproach, Target::kInspection);
  if (action == "approach faulty box") return make(ActionKind::kApproach, Target::kFaultyBox);
  if (action == "approach non-faulty box") {
    return make(ActionKind::kApproach, Target::kNonFaultyBox);
  }
  if (action == "right to hand-over pose" || action == "left to hand-over pose") {
    return make(ActionKind::kApproach, Target::kHandover);
  }
  if (action == "place in faulty box") return make(ActionKind::kPlaceInBox, Target::kFaultyBox);
  if (action == "place in non-faulty box") {
    return make(ActionKind::kPlaceInBox, Target::kNonFaultyBox);
  }
  if (action == "check object status") {
    return make(ActionKind::kCheckStatus, Target::kInspection);
  }
  return std::nullopt;
}

std::optional<OperatorAction> OperatorActionFor(std::string_view action, std::string_view arc) {
  if (action == "pick up gesture") return OperatorAction::kPickUpGesture;
  if (action == "take object" && arc == "hand over") return OperatorAction::kTakeFromYoubot;
  if (action == "put down") return OperatorAction::kPutDown;
  if (action == "fetch object" || action == "fetch dropped object") return OperatorAction::kFetch;
  // from Baxter's right gripper, which holds it out over the table, or from the table where
  // Baxter could not grasp it
  if (action == "take object" || action == "take from table") {
    return OperatorAction::kTakeAtStation;
  }
  if (action == "inspect by hand") return OperatorAction::kInspectByHand;
  if (action == "put into box") return OperatorAction::kPutIntoBox;
  if (action == "final check") return OperatorAction::kFinalCheck;
  return std::nullopt;
}

ActionTable ActionTable::Build(const planning::Model& model) {
  ActionTable table;
  table.actions_.resize(model.actions().size());
  for (std::size_t id = 0; id < model.actions().size(); ++id) {
    const planning::Action& action = model.actions()[id];
    const planning::Arc& arc = model.arc(action.arc);
    ActionEntry& entry = table.actions_[id];
    for (const planning::AgentId agent : action.agents) {
      const planning::Agent& who = model.agent(agent);
      Performance way;
      way.agent = agent;
      way.human = who.human;
      std::string why;
      if (who.human) {
        const std::optional<OperatorAction> behaviour = OperatorActionFor(action.name, arc.name);
        if (behaviour) {
          way.behaviour = *behaviour;
        } else {
          why = "the operator has no behaviour for it";
        }
      } else if (const std::optional<Agent> robot = control::AgentFromName(who.name)) {
        way.robot = *robot;
        if (const std::optional<ActionRequest> request = RobotRequestFor(*robot, action.name)) {
          way.request = *request;
        } else {
          why = who.name + " has no request for it";
        }
      } else {
        why = "'" + who.name + "' is neither the operator nor one of the cell's robots";
      }
      if (!why.empty()) {
        throw planning::GraphError(arc.where,
                                   "action '" + std::string(action.name) + "' of arc '" +
                                       std::string(arc.name) + "' for agent '" + who.name +
                                       "': nothing in the cell performs it (" + why + ")");
      }
      entry.performances.push_back(way);
    }
    entry.needs_free_hand = action.name == "take object" || action.name == "take from table" ||
                            action.name == "fetch object" || action.name == "fetch dropped object";
    entry.inspection = action.name == "check object status";
    entry.blocked_after_drop = action.name == "move to operator" ||
                               action.name == "pick up gesture" || action.name == "open gripper";
  }
  table.choices_.resize(model.arcs().size());
  for (std::size_t id = 0; id < model.arcs().size(); ++id) {
    const planning::Arc& arc = model.arcs()[id];
    table.choices_[id] = LabelOfChoice(arc.name);
    if (!table.choices_[id] && arc.name.starts_with("classified ")) {
      throw planning::GraphError(arc.where, "choice arc '" + std::string(arc.name) +
                                                "': the inspector reads faulty, non faulty or na");
    }
  }
  return table;
}

const ActionEntry& ActionTable::entry(planning::ActionId action) const {
  Check(action >= 0 && static_cast<std::size_t>(action) < actions_.size(), "action id in range");
  return actions_[static_cast<std::size_t>(action)];
}

const Performance& ActionTable::performance(planning::ActionId action,
                                            planning::AgentId agent) const {
  for (const Performance& way : entry(action).performances) {
    if (way.agent == agent) return way;
  }
  Check(false, "the agent is one of the action's allowed agents");
  std::abort();
}

std::optional<perception::InspectionLabel> ActionTable::classified_as(planning::ArcId arc) const {
  Check(arc >= 0 && static_cast<std::size_t>(arc) < choices_.size(), "arc id in range");
  return choices_[static_cast<std::size_t>(arc)];
}

}  // namespace conchrc::app
