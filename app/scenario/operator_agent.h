// What the scenario needs from the operator: perform a planner action (typed: OperatorAction)
// and say when it ended. The simulated operator (app/scenario/simulated_operator.h: the twin's
// body, its watch and the gesture recogniser) is one implementation; the bridge to the real cell
// brings the other (the real operator's gestures recognised from the watch's IMU topic, the
// objects' moves seen by motion capture). Nothing above this interface knows which one runs.
//
// Timing: every call happens on the run's thread between physics steps (or control periods of
// the real cell), in the order the run loop documents (app/scenario/scenario_run.cc): Sense,
// then PollActions, then (after the robots' acknowledgements) PollGestures.
#ifndef CONCHRC_APP_SCENARIO_OPERATOR_AGENT_H_
#define CONCHRC_APP_SCENARIO_OPERATOR_AGENT_H_

#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "app/scenario/action_table.h"

namespace conchrc::app {

// Writes an event of `type` into the run's log (the run adds the time).
using EventFn = std::function<void(const std::string& type, nlohmann::json fields)>;

struct OperatorTask {
  int id = 0;  // the caller's, echoed in the outcome
  OperatorAction action = OperatorAction::kPickUpGesture;
  int object = -1;   // 0-based object index
  std::string name;  // the graph's action name, for the log
};

// An operator task ended: done, or failed with a reason; duration in seconds since Start.
using OperatorFinishFn =
    std::function<void(int id, bool done, const std::string& reason, double duration)>;

class OperatorAgent {
 public:
  virtual ~OperatorAgent() = default;
  // Queues `task` behind those not yet finished (the operator does one thing at a time). It
  // may log how it will be done (a deviation from the suggestion, say); it begins at Advance.
  virtual void Start(const OperatorTask& task) = 0;
  // Begins the next queued task when the operator is free; reports, through the finish
  // callback, tasks that end at once (rejected, or with nothing left to do).
  virtual void Advance() = 0;
  // After every step: the operator's sensors (the watch's IMU samples).
  virtual void Sense() = 0;
  // After every step: the ends of what the operator does, and the next task begun.
  virtual void PollActions() = 0;
  // After every step: the gestures the operator's tasks wait for, recognised or timed out.
  virtual void PollGestures() = 0;
  // Nothing queued, running or waiting for a gesture.
  virtual bool idle() const = 0;
  // An object in each hand: an action that needs a free hand cannot be done now.
  virtual bool hands_full() const = 0;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_OPERATOR_AGENT_H_
