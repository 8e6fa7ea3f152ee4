#include "control/robot_action.h"

namespace conchrc::control {

std::string_view ToString(Agent agent) {
  switch (agent) {
    case Agent::kBaxterLeft:
      return "baxter_left";
    case Agent::kBaxterRight:
      return "baxter_right";
    case Agent::kYoubotBase:
      return "youbot_base";
    case Agent::kYoubotArm:
      return "youbot_arm";
  }
  return "?";
}

std::optional<Agent> AgentFromName(std::string_view name) {
  for (int i = 0; i < kAgentCount; ++i) {
    if (ToString(static_cast<Agent>(i)) == name) return static_cast<Agent>(i);
  }
  return std::nullopt;
}

std::string_view ToString(ActionKind kind) {
  switch (kind) {
    case ActionKind::kApproach:
      return "approach";
    case ActionKind::kGrasp:
      return "grasp";
    case ActionKind::kUngrasp:
      return "ungrasp";
    case ActionKind::kHoldOn:
      return "hold_on";
    case ActionKind::kStop:
      return "stop";
    case ActionKind::kCheckStatus:
      return "check_status";
    case ActionKind::kPlaceInBox:
      return "place_in_box";
    case ActionKind::kMoveTo:
      return "move_to";
  }
  return "?";
}

std::string_view ToString(Target target) {
  switch (target) {
    case Target::kNone:
      return "none";
    case Target::kObject:
      return "object";
    case Target::kInspection:
      return "inspection";
    case Target::kFaultyBox:
      return "faulty_box";
    case Target::kNonFaultyBox:
      return "non_faulty_box";
    case Target::kHandover:
      return "handover";
    case Target::kOperator:
      return "operator";
    case Target::kCarry:
      return "carry";
  }
  return "?";
}

std::string_view ToString(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "";
    case Rejection::kBusy:
      return "busy";
    case Rejection::kUnknownAction:
      return "unknown_action";
    case Rejection::kBadParameter:
      return "bad_parameter";
  }
  return "?";
}

std::string_view ToString(ActionResult result) {
  return result == ActionResult::kDone ? "done" : "failed";
}

std::string_view ToString(FailReason reason) {
  switch (reason) {
    case FailReason::kNone:
      return "";
    case FailReason::kUnreachable:
      return "unreachable";
    case FailReason::kGraspFailed:
      return "grasp_failed";
    case FailReason::kObjectDropped:
      return "object_dropped";
    case FailReason::kTimedOut:
      return "timed_out";
    case FailReason::kStopped:
      return "stopped";
  }
  return "?";
}

}  // namespace conchrc::control
