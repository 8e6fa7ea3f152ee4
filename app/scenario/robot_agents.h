// What the scenario needs from the robots' execution layer: start a grounded action for one of
// the four robot agents, and poll acknowledgements. Implemented over control::ExecutionManager
// (app/scenario/execution_adapter.cc); the bridge would implement it over ROS topics.
#ifndef CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
#define CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_

#include <functional>
#include <optional>
#include <string>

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
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_ROBOT_AGENTS_H_
