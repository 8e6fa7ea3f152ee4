// What the scenario needs from the robots' execution layer: start a typed action for one of the
// four robot agents, and poll acknowledgements. Implemented over control::ExecutionManager
// (app/scenario/execution_adapter.cc); the bridge implements it over the real robots (the
// execution manager's controllers reading states and writing commands through a hardware
// interface at the control rate).
#ifndef CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
#define CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "control/execution_manager.h"

namespace conchrc::app {

// A planner action for a robot agent, typed (app/scenario/action_table.h resolves the graph's
// names once, at load time).
struct RobotTask {
  int id = 0;
  control::Agent agent = control::Agent::kBaxterLeft;
  control::ActionRequest request;  // its object: 0-based object index, -1 for none
};

struct RobotAck {
  int id = 0;
  bool done = false;
  // why it failed, as the execution manager says (kNone when done, or when `detail` says why)
  control::FailReason reason = control::FailReason::kNone;
  // a failure before the execution manager ran the action: rejected at a delayed start, or
  // scene perception gave no usable pose in time ("" otherwise)
  std::string detail;
  double duration = 0.0;
  // The reason for the log: `detail`, else the manager's reason (unreachable, grasp_failed,
  // object_dropped, timed_out, stopped; "" when done).
  std::string reason_text() const {
    return detail.empty() ? std::string(control::ToString(reason)) : detail;
  }
};

// The simulator's forecast of one planned task.
struct RobotForecast {
  bool accepted = false;  // the agent could start it
  bool done = false;      // predicted to end done (else: failed, with `reason`)
  control::FailReason reason = control::FailReason::kNone;
  double duration = 0.0;             // predicted simulated seconds
  double success_probability = 0.0;  // done, times 1 - the task's configured fault probability
  std::string reason_text() const { return std::string(control::ToString(reason)); }
};

// The forecasts of one plan (RobotAgents::StartForecasts), and the wall-clock time they took [s].
struct PlanForecasts {
  std::vector<RobotForecast> forecasts;
  double seconds = 0.0;
};

// Called at each settled view of `check object status` with the view index; the scenario renders
// the inspection camera and feeds the inspector. Returns true when no more views are needed: the
// inspection then ends done at that view; std::nullopt when the view's image is not there yet
// (the arm holds the view and the callback is asked again at the next control tick).
using ViewCallback = std::function<std::optional<bool>(int view_index)>;

class RobotAgents {
 public:
  virtual ~RobotAgents() = default;
  // Starts `task` now; false with `reason` when it cannot start.
  virtual bool Start(const RobotTask& task, std::string* reason) = 0;
  virtual std::optional<RobotAck> PopAck() = 0;
  virtual void SetViewCallback(ViewCallback callback) = 0;
  // The paper's Simulator: predicts each of `plans` run back to back from the present state,
  // without disturbing the robots (agents busy now are taken as idle where they are). Per plan,
  // one forecast per predicted task, in order; fewer than the plan's tasks when one cannot start
  // or is predicted to fail (what follows depends on it); empty when these agents cannot
  // predict. Over the twin the forecasts are done when StartForecasts returns; over real robots
  // (ScenarioLoop::forecasts_in_background) they run on a worker thread from the state at the
  // call while the loop goes on. False (nothing started) while a forecast is pending.
  virtual bool StartForecasts(const std::vector<std::vector<RobotTask>>& plans) = 0;
  // The forecasts of the pending StartForecasts, one per plan in its order, once all are done
  // (on the caller's thread); nullopt while they run, or when none is pending.
  virtual std::optional<std::vector<PlanForecasts>> TakeForecasts() = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
