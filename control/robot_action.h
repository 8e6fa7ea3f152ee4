// What a robot agent of the cell is asked to do and what it answers: the typed vocabulary between
// the planner's side (app/scenario: graph actions become requests) and the execution manager
// (control/execution_manager.h), and back (acknowledgements with a typed failure reason).
#ifndef CONCHRC_CONTROL_ROBOT_ACTION_H_
#define CONCHRC_CONTROL_ROBOT_ACTION_H_

#include <optional>
#include <string_view>

namespace conchrc::control {

enum class Agent { kBaxterLeft = 0, kBaxterRight = 1, kYoubotBase = 2, kYoubotArm = 3 };
inline constexpr int kAgentCount = 4;
std::string_view ToString(Agent agent);  // the graph's agent names: baxter_left, ...
// The agent of a graph's agent name; nullopt for others (the operator is not a robot agent).
// (The graph's action names become requests in the app: app/scenario/action_table.h.)
std::optional<Agent> AgentFromName(std::string_view name);

enum class ActionKind {
  kApproach,     // arms: move the gripper to `target` (carrying what it holds)
  kGrasp,        // arms: close on `object`; done only with both fingers on it, then attached
  kUngrasp,      // arms: open and detach (the youBot's `release`)
  kHoldOn,       // arms: keep the present pose (done at the next tick)
  kStop,         // any agent: halt what runs (acknowledged as stopped) and hold
  kCheckStatus,  // right arm: to the inspection pose, then N views turning wrist w2
  kPlaceInBox,   // arms: approach above the box `target`, release (the object falls in)
  kMoveTo,       // youBot base: to `target` (kObject: next to it; kOperator: the hand-over spot)
};
std::string_view ToString(ActionKind kind);

enum class Target {
  kNone,
  kObject,        // object `object` where it stands (Baxter: on the table; youBot: on the floor)
  kInspection,    // before the inspection camera
  kFaultyBox,     // above the faulty box
  kNonFaultyBox,  // above the non-faulty box
  kHandover,      // arm-to-arm hand-over (right presents; left grasps what the right holds)
  kOperator,      // Baxter: the hand-back point; youBot base: the spot by the operator;
                  // youBot arm: the hand-over configuration
  kCarry,         // youBot arm: the carry configuration
};
std::string_view ToString(Target target);

struct ActionRequest {
  ActionKind kind = ActionKind::kHoldOn;
  Target target = Target::kNone;
  int object = -1;  // index into KnowledgeBase::objects, for kObject targets and grasps
};

enum class Rejection { kNone, kBusy, kUnknownAction, kBadParameter };
std::string_view ToString(Rejection rejection);

struct StartResult {
  bool accepted = false;
  Rejection reason = Rejection::kNone;
  explicit operator bool() const { return accepted; }
};

enum class ActionResult { kDone, kFailed };
enum class FailReason { kNone, kUnreachable, kGraspFailed, kObjectDropped, kTimedOut, kStopped };
std::string_view ToString(ActionResult result);
std::string_view ToString(FailReason reason);  // unreachable, grasp_failed, ... ("" for kNone)

struct Acknowledgement {
  Agent agent = Agent::kBaxterLeft;
  ActionRequest request;
  ActionResult result = ActionResult::kDone;
  FailReason reason = FailReason::kNone;
  bool injected_fault = false;  // the failure was an injected fault (grasp miss, drop)
  double start_time = 0.0;      // simulated s
  double duration = 0.0;        // simulated s
};

// A settled inspection view: the app renders the inspection camera and classifies.
struct InspectionView {
  int object = -1;
  int index = 0;       // 0 .. views-1
  double angle = 0.0;  // wrist w2 angle, rad
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_ROBOT_ACTION_H_
