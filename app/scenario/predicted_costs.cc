#include "app/scenario/predicted_costs.h"

#include <algorithm>

#include "planning/traversal.h"

namespace conchrc::app {
namespace {

using planning::ActionId;
using planning::AgentId;
using planning::ArcId;
using planning::GraphId;

bool PredecessorsDone(const planning::Engine& engine, ActionId action) {
  const planning::Model& model = engine.model();
  const planning::Action& spec = model.action(action);
  const ActionId first = model.arc(spec.arc).first_action;
  return std::all_of(spec.predecessors.begin(), spec.predecessors.end(),
                     [&](int index) { return engine.done(first + index); });
}

}  // namespace

PredictedCosts::PredictedCosts(const ActionTable* table, double failure_penalty)
    : table_(table), failure_penalty_(failure_penalty) {}

planning::ActionCostFn PredictedCosts::CostFn() const {
  return [this](const planning::Model&, ActionId action, AgentId agent) {
    return cost(action, agent);
  };
}

std::optional<double> PredictedCosts::cost(ActionId action, AgentId agent) const {
  const auto it = costs_.find({action, agent});
  if (it == costs_.end()) return std::nullopt;
  return it->second;
}

std::vector<std::pair<ActionId, AgentId>> PredictedCosts::Chain(
    const planning::Engine& engine, const planning::TaskPlanner& planner, GraphId instance) const {
  const planning::Model& model = engine.model();
  std::vector<std::pair<ActionId, AgentId>> chain;
  if (engine.met(model.graph(instance).root)) return chain;
  if (!planner.Started(instance) && !planner.MayStart(instance)) return chain;
  const planning::PathSummary path = planning::SelectedPath(engine, instance);
  if (!(path.cost < planning::kInfinity)) return chain;
  std::vector<ArcId> arcs = path.arcs;
  std::stable_sort(arcs.begin(), arcs.end(), [&](ArcId a, ArcId b) {
    return model.rank(model.arc(a).parent) < model.rank(model.arc(b).parent);
  });
  for (const ArcId arc : arcs) {
    const planning::Arc& spec = model.arc(arc);
    // the path runs on through entangled sources: their instances forecast their own work
    if (planner.TopInstance(spec.graph) != instance) continue;
    if (spec.action_count == 0) {
      if (planner.IsChoice(arc)) break;  // what follows depends on perception
      continue;
    }
    for (int i = 0; i < spec.action_count; ++i) {
      const ActionId action = spec.first_action + i;
      if (engine.done(action)) continue;
      AgentId agent = planning::kNone;
      double best = planning::kInfinity;
      for (const AgentId allowed : model.action(action).agents) {
        const double cost = engine.ActionCost(action, allowed);
        if (cost < best) {
          best = cost;
          agent = allowed;
        }
      }
      if (agent == planning::kNone || model.agent(agent).human) continue;
      if (planner.busy(agent)) return chain;  // mid-action: the rest would start from a guess
      if (chain.empty() && !(engine.arc_feasible(arc) && PredecessorsDone(engine, action))) {
        return chain;  // the instance cannot act now
      }
      chain.emplace_back(action, agent);
    }
  }
  return chain;
}

PredictedCosts::Request PredictedCosts::Prepare(const planning::Engine& engine,
                                                const planning::TaskPlanner& planner) const {
  const planning::Model& model = engine.model();
  Request request;
  for (const GraphId instance : model.concurrent()) {
    std::vector<std::pair<ActionId, AgentId>> chain = Chain(engine, planner, instance);
    if (chain.empty()) continue;
    std::vector<RobotTask>& plan = request.plans.emplace_back();
    for (const auto& [action, agent] : chain) {
      const Performance& way = table_->performance(action, agent);
      RobotTask task;
      task.agent = way.robot;
      task.request = way.request;
      task.request.object = model.graph(instance).object - 1;
      plan.push_back(std::move(task));
    }
    request.instances.push_back(instance);
    request.chains.push_back(std::move(chain));
  }
  return request;
}

bool PredictedCosts::Apply(const Request& request, const std::vector<PlanForecasts>& predicted,
                           std::vector<InstanceForecast>* forecasts) {
  bool changed = false;
  for (std::size_t k = 0; k < request.instances.size() && k < predicted.size(); ++k) {
    const std::vector<std::pair<ActionId, AgentId>>& chain = request.chains[k];
    InstanceForecast record;
    record.instance = request.instances[k];
    record.seconds = predicted[k].seconds;
    const std::vector<RobotForecast>& plan = predicted[k].forecasts;
    for (std::size_t i = 0; i < plan.size() && i < chain.size(); ++i) {
      const RobotForecast& forecast = plan[i];
      if (!forecast.accepted) break;
      // a failure forecast from a forecast world (not the first step) is not charged: such
      // chains have predicted a youBot approach unreachable that the twin then reached
      if (i > 0 && !forecast.done) break;
      const double cost =
          forecast.duration + (1.0 - forecast.success_probability) * failure_penalty_;
      const auto [it, inserted] = costs_.try_emplace(chain[i], cost);
      if (inserted || it->second != cost) changed = true;
      it->second = cost;
      record.entries.push_back({chain[i].first, chain[i].second, forecast, cost});
    }
    if (forecasts) forecasts->push_back(std::move(record));
  }
  return changed;
}

}  // namespace conchrc::app
