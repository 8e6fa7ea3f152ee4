// What the scenario needs from the robots' execution layer: start a grounded action for one of
// the four robot agents, and poll acknowledgements. Implemented over control::ExecutionManager
// (app/scenario/execution_adapter.cc); the bridge would implement it over ROS topics.
#ifndef CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
#define CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_

#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace conchrc::app {

// A planner action for a robot agent, by the graph's names (models/graphs/inspection.yaml).
struct RobotTask {
  int id = 0;
  std::string agent;   // baxter_left, baxter_right, youbot_base, youbot_arm
  std::string action;  // e.g. "move to object", "approach camera", "left grasp"
  std::string arc;     // the hyper-arc, e.g. "hand-over"
  int object = -1;     // 0-based object index
};

struct RobotAck {
  int id = 0;
  bool done = false;
  std::string reason;  // unreachable, grasp_failed, object_dropped, timed_out, stopped, ...
  double duration = 0.0;
};

// The simulator's forecast of one planned task.
struct RobotForecast {
  bool accepted = false;  // the agent could start it
  bool done = false;      // predicted to end done (else: failed, with `reason`)
  std::string reason;
  double duration = 0.0;             // predicted simulated seconds
  double success_probability = 0.0;  // done, times 1 - the task's configured fault probability
};

// Called at each settled view of `check object status` with the view index; the scenario renders
// the inspection camera and feeds the inspector. Returns true when no more views are needed.
using ViewCallback = std::function<bool(int view_index)>;

class RobotAgents {
 public:
  virtual ~RobotAgents() = default;
  // Starts `task` now; false with `reason` when it cannot start.
  virtual bool Start(const RobotTask& task, std::string* reason) = 0;
  virtual std::optional<RobotAck> PopAck() = 0;
  virtual void SetViewCallback(ViewCallback callback) = 0;
  // The paper's Simulator: predicts `plan` run back to back from the present state, without
  // disturbing the robots (agents busy now are taken as idle where they are). One forecast per
  // predicted task, in order; fewer than the plan's tasks when one cannot start or is predicted
  // to fail (what follows depends on it); empty when these agents cannot predict.
  virtual std::vector<RobotForecast> Forecast(const std::vector<RobotTask>& plan) = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
