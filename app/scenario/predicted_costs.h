// The paper's Simulator in the planner's loop: predicted durations become the action costs the
// task planner allocates by and ranks graph instances by (the next object is the one whose
// whole operation is predicted quickest).
//
// Prepare() and Apply() run in the TaskPlanner's before-allocation hook whenever the state has
// changed (planning_costs.h; over real robots Apply comes cycles later). For
// every top-level graph instance that could act now they forecast, from the present state and
// back to back (RobotAgents::StartForecasts), the robot actions left on the path the engine
// follows: the path's unsolved arcs of that instance (not those of entangled sources, which
// forecast their own) in the topological order of their parents, each arc's undone actions in
// order, each by its cheapest allowed agent. The chain skips human actions (the operator is not
// predicted: their file costs stay) and ends at a choice arc (what follows depends on perception)
// and at an action whose agent is busy (mid-action: the predicted world would not be the real one).
// An instance is forecast only when its first robot action is feasible now with its agent idle and,
// when it has not started, when it may start (its planner group is free: the moment the next object
// is chosen).
//
// A forecast action costs its predicted duration plus (1 - its predicted success probability)
// times the planner's failure penalty: the expected time when a failure costs what the planner
// charges for one (a predicted failure, e.g. an unreachable object, costs the whole penalty
// rather than +inf, so a wrong prediction cannot end the run). Only the first action of a chain,
// forecast from the real state, is charged for a predicted failure: a failure forecast from the
// forecast world further down the chain (seen: a youBot approach after the drive, predicted
// unreachable, which the twin then reached) leaves that action's cost as it was. Actions never
// forecast keep the graph file's costs.
#ifndef CONCHRC_APP_SCENARIO_PREDICTED_COSTS_H_
#define CONCHRC_APP_SCENARIO_PREDICTED_COSTS_H_

#include <map>
#include <utility>
#include <vector>

#include "app/scenario/action_table.h"
#include "app/scenario/robot_agents.h"
#include "planning/engine.h"
#include "planning/task_planner.h"

namespace conchrc::app {

// One instance's forecast, for the run's events and the Simulator's module time.
struct InstanceForecast {
  planning::GraphId instance = planning::kNone;
  struct Entry {
    planning::ActionId action = planning::kNone;
    planning::AgentId agent = planning::kNone;
    RobotForecast forecast;
    double cost = 0.0;  // what the planner now uses
  };
  std::vector<Entry> entries;
  double seconds = 0.0;  // wall-clock time of the forecast
};

class PredictedCosts {
 public:
  // `table` resolves the planned actions into robot tasks; kept by pointer.
  PredictedCosts(const ActionTable* table, double failure_penalty);

  // The base cost hook for the TaskPlanner: the forecast cost where there is one.
  planning::ActionCostFn CostFn() const;

  // What can be forecast now (see the file comment): per instance its chain and the chain's
  // robot tasks, for RobotAgents::StartForecasts.
  struct Request {
    std::vector<planning::GraphId> instances;
    std::vector<std::vector<std::pair<planning::ActionId, planning::AgentId>>> chains;
    std::vector<std::vector<RobotTask>> plans;
  };
  Request Prepare(const planning::Engine& engine, const planning::TaskPlanner& planner) const;
  // The forecasts of `request` (one per plan) become costs. Returns true when a cost changed;
  // `forecasts` receives one record per forecast instance.
  bool Apply(const Request& request, const std::vector<PlanForecasts>& predicted,
             std::vector<InstanceForecast>* forecasts);

  // The forecast cost of `action` by `agent`, if any.
  std::optional<double> cost(planning::ActionId action, planning::AgentId agent) const;

 private:
  // The robot actions left on `instance`'s followed path, in order, with their agents; empty
  // when the instance cannot be forecast now.
  std::vector<std::pair<planning::ActionId, planning::AgentId>> Chain(
      const planning::Engine& engine, const planning::TaskPlanner& planner,
      planning::GraphId instance) const;

  const ActionTable* table_;
  double failure_penalty_;
  std::map<std::pair<planning::ActionId, planning::AgentId>, double> costs_;
};

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_PREDICTED_COSTS_H_
