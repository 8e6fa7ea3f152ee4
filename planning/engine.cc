#include "planning/engine.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <utility>

namespace conchrc::planning {

namespace {

// Broken internal invariant: abort with the condition's text (never used for bad input).
#define PLANNING_DEMAND(condition)                                                       \
  do {                                                                                   \
    if (!(condition)) {                                                                  \
      std::fprintf(stderr, "%s:%d: planning invariant failed: %s\n", __FILE__, __LINE__, \
                   #condition);                                                          \
      std::abort();                                                                      \
    }                                                                                    \
  } while (false)

EventResult Reject(EventStatus status, std::string message) {
  return EventResult{status, std::move(message)};
}

bool SameCost(double a, double b) { return a == b || (std::isinf(a) && std::isinf(b)); }

template <typename Fn>
void ForEachDependent(const Model& model, NodeId n, Fn&& fn) {
  ForEachCostDependent(model, n, std::forward<Fn>(fn));
}

}  // namespace

const char* ToString(EventStatus status) {
  switch (status) {
    case EventStatus::kAccepted:
      return "accepted";
    case EventStatus::kUnknownName:
      return "unknown name";
    case EventStatus::kAmbiguousName:
      return "ambiguous name";
    case EventStatus::kUnknownAgent:
      return "unknown agent";
    case EventStatus::kNotFeasible:
      return "not feasible";
    case EventStatus::kMirrored:
      return "mirrored node";
    case EventStatus::kAlreadyDone:
      return "already done";
    case EventStatus::kOutOfOrder:
      return "out of order";
    case EventStatus::kAgentNotAllowed:
      return "agent not allowed";
    case EventStatus::kMalformed:
      return "malformed event";
  }
  return "?";
}

const char* ToString(GraphStatus status) {
  switch (status) {
    case GraphStatus::kSolved:
      return "solved";
    case GraphStatus::kActive:
      return "active";
    case GraphStatus::kWaiting:
      return "waiting";
    case GraphStatus::kInactive:
      return "inactive";
    case GraphStatus::kFailed:
      return "failed";
  }
  return "?";
}

Engine::Engine(std::shared_ptr<const Model> model, EngineOptions options)
    : model_(std::move(model)), options_(options) {
  PLANNING_DEMAND(model_ != nullptr);
  const Model& m = *model_;
  const std::size_t nodes = m.nodes().size(), arcs = m.arcs().size(), graphs = m.graphs().size();
  state_.met.assign(nodes, 0);
  state_.node_feasible.assign(nodes, 0);
  state_.has_solved_in.assign(nodes, 0);
  state_.solved.assign(arcs, 0);
  state_.disabled.assign(arcs, 0);
  state_.arc_feasible.assign(arcs, 0);
  state_.unmet_children.assign(arcs, 0);
  for (std::size_t a = 0; a < arcs; ++a)
    state_.unmet_children[a] = static_cast<std::int32_t>(m.arcs()[a].children.size());
  state_.done.assign(m.actions().size(), 0);
  state_.active.assign(graphs, 0);
  state_.feasible_count.assign(graphs, 0);
  // Top-level graphs are active; lower graphs become active through their arcs.
  for (GraphId g = 0; g < static_cast<GraphId>(graphs); ++g) {
    if (m.graph(g).role != GraphRole::kLower) {
      state_.active[Index(g)] = 1;
      RefreshGraph(g);
    }
  }
  queued_.assign(nodes, 0);
  if (options_.lazy_costs) forest_ = std::make_shared<const CostForest>(m);
  RefreshCosts();
}

// ---------------------------------------------------------------------------------------------
// Feasibility bookkeeping.

bool Engine::Cond1(ArcId a) const {
  return state_.unmet_children[Index(a)] == 0 && !state_.solved[Index(a)] &&
         !state_.disabled[Index(a)] && state_.active[Index(model_->arc(a).graph)];
}

bool Engine::ComputeNodeFeasible(NodeId n) const {
  const Node& node = model_->node(n);
  if (!state_.active[Index(node.graph)] || state_.met[Index(n)]) return false;
  if (node.leaf) return node.mirror_of == kNone;
  return state_.has_solved_in[Index(n)] != 0;
}

bool Engine::ComputeArcFeasible(ArcId a) const {
  if (!Cond1(a)) return false;
  const GraphId lower = model_->arc(a).lower;
  return lower == kNone || state_.feasible_count[Index(lower)] > 0;
}

void Engine::AdjustCount(GraphId g, int delta) {
  const std::int32_t before = state_.feasible_count[Index(g)];
  state_.feasible_count[Index(g)] += delta;
  state_.total_feasible += delta;
  PLANNING_DEMAND(state_.feasible_count[Index(g)] >= 0);
  const bool was = before > 0, is = state_.feasible_count[Index(g)] > 0;
  const ArcId refines = model_->graph(g).refines;
  if (was != is && refines != kNone) RefreshArc(refines);
}

void Engine::SetNodeFeasible(NodeId n, bool value) {
  if ((state_.node_feasible[Index(n)] != 0) == value) return;
  state_.node_feasible[Index(n)] = value ? 1 : 0;
  AdjustCount(model_->node(n).graph, value ? 1 : -1);
}

void Engine::RefreshNode(NodeId n) { SetNodeFeasible(n, ComputeNodeFeasible(n)); }

void Engine::RefreshArc(ArcId a) {
  const Arc& arc = model_->arc(a);
  if (arc.lower != kNone) {
    const bool enable = Cond1(a);
    if ((state_.active[Index(arc.lower)] != 0) != enable) {
      state_.active[Index(arc.lower)] = enable ? 1 : 0;
      RefreshGraph(arc.lower);
    }
  }
  const bool value = ComputeArcFeasible(a);
  if ((state_.arc_feasible[Index(a)] != 0) == value) return;
  state_.arc_feasible[Index(a)] = value ? 1 : 0;
  AdjustCount(arc.graph, value ? 1 : -1);
}

void Engine::RefreshGraph(GraphId g) {
  const Graph& graph = model_->graph(g);
  for (NodeId n = graph.first_node; n < graph.end_node; ++n) RefreshNode(n);
  for (ArcId a = graph.first_arc; a < graph.end_arc; ++a) RefreshArc(a);
}

// ---------------------------------------------------------------------------------------------
// Applying events (validated by the callers).

void Engine::ApplyMeet(NodeId n) {
  std::vector<NodeId> to_meet{n};
  Drain(&to_meet);
  PropagateCosts();
}

void Engine::Drain(std::vector<NodeId>* to_meet) {
  while (!to_meet->empty()) {
    const NodeId v = to_meet->back();
    to_meet->pop_back();
    if (state_.met[Index(v)]) continue;
    state_.met[Index(v)] = 1;
    RefreshNode(v);
    MarkCostDirty(v);
    const Node& node = model_->node(v);
    for (ArcId a : node.out_arcs) {
      --state_.unmet_children[Index(a)];
      RefreshArc(a);
    }
    for (NodeId mirror : node.mirrors) to_meet->push_back(mirror);
    if (node.refined_root_of != kNone && !state_.solved[Index(node.refined_root_of)]) {
      ApplySolve(node.refined_root_of, to_meet);
    }
  }
}

void Engine::ApplySolve(ArcId a, std::vector<NodeId>* to_meet) {
  const Arc& arc = model_->arc(a);
  // siblings feasible now that share a child become unfeasible (collected before any change)
  std::vector<ArcId> siblings;
  for (NodeId c : arc.children)
    for (ArcId other : model_->node(c).out_arcs)
      if (other != a && state_.arc_feasible[Index(other)]) siblings.push_back(other);
  state_.solved[Index(a)] = 1;
  for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i)
    state_.done[Index(i)] = 1;
  for (ArcId other : siblings) {
    if (state_.disabled[Index(other)]) continue;
    state_.disabled[Index(other)] = 1;
    RefreshArc(other);
    MarkCostDirty(model_->arc(other).parent);
  }
  RefreshArc(a);
  state_.has_solved_in[Index(arc.parent)] = 1;
  RefreshNode(arc.parent);
  MarkCostDirty(arc.parent);
  if (arc.lower != kNone) {
    const NodeId lower_root = model_->graph(arc.lower).root;
    to_meet->push_back(lower_root);
    to_meet->push_back(arc.parent);
  } else if (options_.meet_parent_on_solve) {
    to_meet->push_back(arc.parent);
  }
}

std::string Engine::WhyNodeNotFeasible(NodeId n) const {
  const Node& node = model_->node(n);
  if (!state_.active[Index(node.graph)]) {
    return "its graph '" + model_->graph(node.graph).name +
           "' is not active (the hyper-arc it "
           "refines is not enabled)";
  }
  return "no solved hyper-arc leads into it";
}

std::string Engine::WhyArcNotFeasible(ArcId a) const {
  const Arc& arc = model_->arc(a);
  if (state_.solved[Index(a)]) return "it is solved already";
  if (state_.disabled[Index(a)]) return "an alternative sharing a child was solved";
  if (!state_.active[Index(arc.graph)]) {
    return "its graph '" + model_->graph(arc.graph).name + "' is not active";
  }
  for (NodeId c : arc.children)
    if (!state_.met[Index(c)]) return "child '" + model_->QualifiedName(c) + "' is not met";
  if (arc.lower != kNone) {
    return "its lower graph '" + model_->graph(arc.lower).name + "' is not feasible";
  }
  return "it is not feasible";
}

EventResult Engine::MeetNode(NodeId n) {
  if (n < 0 || Index(n) >= model_->nodes().size()) {
    return Reject(EventStatus::kUnknownName, "no node with id " + std::to_string(n));
  }
  const Node& node = model_->node(n);
  const std::string name = model_->QualifiedName(n);
  if (state_.met[Index(n)]) return Reject(EventStatus::kAlreadyDone, "node '" + name + "' is met");
  if (node.mirror_of != kNone) {
    return Reject(EventStatus::kMirrored, "node '" + name + "' mirrors '" +
                                              model_->QualifiedName(node.mirror_of) +
                                              "': it is met when that node is");
  }
  if (!state_.node_feasible[Index(n)]) {
    return Reject(EventStatus::kNotFeasible,
                  "node '" + name + "' is not feasible: " + WhyNodeNotFeasible(n));
  }
  ApplyMeet(n);
  return {};
}

EventResult Engine::MeetNode(std::string_view name) {
  bool ambiguous = false;
  const NodeId n = model_->FindNode(name, &ambiguous);
  if (ambiguous) {
    return Reject(EventStatus::kAmbiguousName, "node name '" + std::string(name) +
                                                   "' is used by several graphs: write graph/name");
  }
  if (n == kNone)
    return Reject(EventStatus::kUnknownName, "unknown node '" + std::string(name) + "'");
  return MeetNode(n);
}

EventResult Engine::SolveArc(ArcId a) {
  if (a < 0 || Index(a) >= model_->arcs().size()) {
    return Reject(EventStatus::kUnknownName, "no hyper-arc with id " + std::to_string(a));
  }
  const std::string name = model_->QualifiedArcName(a);
  if (state_.solved[Index(a)]) {
    return Reject(EventStatus::kAlreadyDone, "hyper-arc '" + name + "' is solved already");
  }
  if (!state_.arc_feasible[Index(a)]) {
    return Reject(EventStatus::kNotFeasible,
                  "hyper-arc '" + name + "' is not feasible: " + WhyArcNotFeasible(a));
  }
  std::vector<NodeId> to_meet;
  ApplySolve(a, &to_meet);
  Drain(&to_meet);
  PropagateCosts();
  return {};
}

EventResult Engine::SolveArc(std::string_view name) {
  bool ambiguous = false;
  const ArcId a = model_->FindArc(name, &ambiguous);
  if (ambiguous) {
    return Reject(EventStatus::kAmbiguousName, "hyper-arc name '" + std::string(name) +
                                                   "' is used by several graphs: write graph/name");
  }
  if (a == kNone) {
    return Reject(EventStatus::kUnknownName, "unknown hyper-arc '" + std::string(name) + "'");
  }
  return SolveArc(a);
}

EventResult Engine::DoAction(ActionId id, AgentId agent) {
  if (id < 0 || Index(id) >= model_->actions().size()) {
    return Reject(EventStatus::kUnknownName, "no action with id " + std::to_string(id));
  }
  const Action& action = model_->action(id);
  const ArcId a = action.arc;
  const Arc& arc = model_->arc(a);
  const std::string name = model_->QualifiedArcName(a) + ":" + action.name;
  if (agent != kNone && (agent < 0 || Index(agent) >= model_->agents().size())) {
    return Reject(EventStatus::kUnknownAgent, "no agent with id " + std::to_string(agent));
  }
  if (state_.done[Index(id)])
    return Reject(EventStatus::kAlreadyDone, "action '" + name + "' is done");
  if (!state_.arc_feasible[Index(a)]) {
    return Reject(EventStatus::kNotFeasible,
                  "action '" + name + "': hyper-arc is not feasible: " + WhyArcNotFeasible(a));
  }
  for (int p : action.predecessors) {
    if (!state_.done[Index(arc.first_action + p)]) {
      return Reject(EventStatus::kOutOfOrder, "action '" + name + "' must wait for '" +
                                                  model_->action(arc.first_action + p).name + "'");
    }
  }
  if (agent != kNone &&
      std::find(action.agents.begin(), action.agents.end(), agent) == action.agents.end()) {
    return Reject(EventStatus::kAgentNotAllowed,
                  "agent '" + model_->agent(agent).name + "' may not perform '" + name + "'");
  }
  state_.done[Index(id)] = 1;
  MarkCostDirty(arc.parent);
  bool all = true;
  for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i)
    all = all && state_.done[Index(i)];
  std::vector<NodeId> to_meet;
  if (all) ApplySolve(a, &to_meet);
  Drain(&to_meet);
  PropagateCosts();
  return {};
}

EventResult Engine::DoAction(std::string_view arc_name, std::string_view action_name,
                             std::string_view agent_name) {
  bool ambiguous = false;
  const ArcId a = model_->FindArc(arc_name, &ambiguous);
  if (ambiguous) {
    return Reject(EventStatus::kAmbiguousName, "hyper-arc name '" + std::string(arc_name) +
                                                   "' is used by several graphs: write graph/name");
  }
  if (a == kNone) {
    return Reject(EventStatus::kUnknownName, "unknown hyper-arc '" + std::string(arc_name) + "'");
  }
  const ActionId id = model_->FindAction(a, action_name);
  if (id == kNone) {
    return Reject(EventStatus::kUnknownName, "hyper-arc '" + model_->QualifiedArcName(a) +
                                                 "' has no action '" + std::string(action_name) +
                                                 "'");
  }
  AgentId agent = kNone;
  if (!agent_name.empty()) {
    agent = model_->FindAgent(agent_name);
    if (agent == kNone) {
      return Reject(EventStatus::kUnknownAgent, "unknown agent '" + std::string(agent_name) + "'");
    }
  }
  return DoAction(id, agent);
}

GraphStatus Engine::status(GraphId g) const {
  const Graph& graph = model_->graph(g);
  if (state_.met[Index(graph.root)]) return GraphStatus::kSolved;
  if (!state_.active[Index(g)]) return GraphStatus::kInactive;
  if (state_.feasible_count[Index(g)] > 0) return GraphStatus::kActive;
  // nothing feasible in the graph itself: lower graphs of enabled arcs may still progress
  for (ArcId a = graph.first_arc; a < graph.end_arc; ++a) {
    const GraphId lower = model_->arc(a).lower;
    if (lower != kNone && state_.active[Index(lower)] && state_.feasible_count[Index(lower)] > 0)
      return GraphStatus::kActive;
  }
  for (NodeId leaf : graph.leaves) {
    const Node& node = model_->node(leaf);
    if (node.entangled && !state_.met[Index(leaf)]) return GraphStatus::kWaiting;
  }
  return GraphStatus::kFailed;
}

// ---------------------------------------------------------------------------------------------
// Costs.

double Engine::ActionCost(ActionId id, AgentId agent) const {
  const Action& action = model_->action(id);
  if (cost_fn_) {
    if (const std::optional<double> cost = cost_fn_(*model_, id, agent)) return *cost;
  }
  for (std::size_t i = 0; i < action.agents.size(); ++i)
    if (action.agents[i] == agent) return action.agent_costs[i];
  return action.agent_costs.empty() ? 0.0 : action.agent_costs.front();
}

double Engine::RemainingArcCost(ArcId a) const {
  const Arc& arc = model_->arc(a);
  // a refined arc whose lower graph's cost substitutes for its own has nothing of its own left
  // (it holds no actions: the lower graph's arcs do)
  if (arc.lower != kNone && model_->refined_arc_cost() == RefinedArcCost::kSubstitute) return 0.0;
  double total = arc.cost;
  for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i) {
    if (state_.done[Index(i)]) continue;
    const Action& action = model_->action(i);
    double best = action.agents.empty() ? ActionCost(i, kNone) : kInfinity;
    for (AgentId agent : action.agents) best = std::min(best, ActionCost(i, agent));
    total += best;
  }
  return total;
}

template <typename Cost>
double Engine::ArcValue(ArcId a, const Cost& cost) const {
  const Arc& arc = model_->arc(a);
  double total = RemainingArcCost(a);
  if (arc.lower == kNone) {
    for (NodeId c : arc.children) total += cost(c);
  } else if (model_->refined_arc_cost() == RefinedArcCost::kSubstitute) {
    total += cost(model_->graph(arc.lower).root);
    for (NodeId c : arc.children) total += cost(c);
  } else {
    total += cost(model_->graph(arc.lower).root);
    for (NodeId c : arc.unmapped_children) total += cost(c);
  }
  return total;
}

template <typename Cost>
double Engine::ComputeCost(NodeId n, const Cost& cost, ArcId* best) const {
  *best = kNone;
  if (state_.met[Index(n)]) return 0.0;
  const Node& node = model_->node(n);
  if (node.mirror_of != kNone) {
    // a lower leaf counts its own cost when costs substitute (the upper child is counted by the
    // refined arc), else carries its upper child's cost; an entangled leaf only says whether its
    // source can still be met (its source graph's planner counts that work, once)
    if (!node.entangled && model_->refined_arc_cost() == RefinedArcCost::kSubstitute)
      return node.cost;
    const double source = cost(node.mirror_of);
    return node.entangled && !std::isinf(source) ? 0.0 : source;
  }
  if (node.leaf || state_.has_solved_in[Index(n)]) return node.cost;
  double value = kInfinity;
  for (ArcId a : node.in_arcs) {
    if (state_.disabled[Index(a)]) continue;
    const double v = ArcValue(a, cost);
    if (v < value) {
      value = v;
      *best = a;
    }
  }
  return node.cost + value;
}

double Engine::remaining_cost() const {
  const Model& m = *model_;
  double total = 0.0;
  for (GraphId g : m.concurrent()) total += remaining_cost(m.graph(g).root);
  if (m.graph(m.top()).role == GraphRole::kTermination)
    total += remaining_cost(m.graph(m.top()).root);
  return total;
}

std::vector<double> Engine::CostsFromScratch() const {
  std::vector<double> cost(model_->nodes().size(), kInfinity);
  const auto get = [&cost](NodeId v) { return cost[Index(v)]; };
  ArcId best = kNone;
  for (NodeId n : model_->topological_order()) cost[Index(n)] = ComputeCost(n, get, &best);
  return cost;
}

void Engine::RefreshCosts() {
  cost_.assign(model_->nodes().size(), kInfinity);
  best_.assign(model_->nodes().size(), kNone);
  const auto get = [this](NodeId v) { return cost_[Index(v)]; };
  for (NodeId n : model_->topological_order()) {
    ArcId best = kNone;
    cost_[Index(n)] = ComputeCost(n, get, &best);
    best_[Index(n)] = best;
  }
  if (forest_) {
    lazy_.Reset(*forest_, cost_);
    cost_.clear();  // the lazy costs are the only ones from now on
    cost_.shrink_to_fit();
  }
  heap_.clear();
  std::fill(queued_.begin(), queued_.end(), 0);
}

void Engine::SetActionCostFn(ActionCostFn fn) {
  cost_fn_ = std::move(fn);
  RefreshCosts();
}

void Engine::MarkCostDirty(NodeId n) {
  if (queued_[Index(n)]) return;
  queued_[Index(n)] = 1;
  heap_.push_back(model_->rank(n));
  std::push_heap(heap_.begin(), heap_.end(), std::greater<>());
}

void Engine::PropagateCosts() {
  if (forest_) {
    PropagateLazyCosts();
    return;
  }
  const std::vector<NodeId>& order = model_->topological_order();
  const auto get = [this](NodeId v) { return cost_[Index(v)]; };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const NodeId n = order[Index(heap_.back())];
    heap_.pop_back();
    queued_[Index(n)] = 0;
    ArcId best = kNone;
    const double value = ComputeCost(n, get, &best);
    best_[Index(n)] = best;
    if (SameCost(value, cost_[Index(n)])) continue;
    cost_[Index(n)] = value;
    ForEachDependent(*model_, n, [&](NodeId d) { MarkCostDirty(d); });
  }
}

void Engine::PropagateLazyCosts() {
  const std::vector<NodeId>& order = model_->topological_order();
  const CostForest& forest = *forest_;
  const auto get = [this, &forest](NodeId v) { return lazy_.Get(forest, v); };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const NodeId x = order[Index(heap_.back())];
    heap_.pop_back();
    queued_[Index(x)] = 0;
    ArcId best = kNone;
    const double value = ComputeCost(x, get, &best);
    best_[Index(x)] = best;
    const double before = get(x);
    if (SameCost(value, before)) continue;
    // x's subtree shifts with it; what its tree paths do not carry is recomputed
    lazy_.Set(forest, x, value);
    if (std::isinf(before)) {
      // back from +infinity (a lower root met by reporting its refined arc solved): the best
      // arcs of the subtree were left when it became infinite, so recompute all of it (rare)
      const std::vector<NodeId>& euler = forest.order();
      for (int i = forest.begin(x) + 1; i < forest.end(x); ++i) MarkCostDirty(euler[Index(i)]);
    }
    if (!forest.overflow(x)) {
      for (NodeId d : forest.notify(x)) MarkCostDirty(d);
      continue;
    }
    const std::vector<NodeId>& euler = forest.order();
    for (int i = forest.begin(x); i < forest.end(x); ++i) {
      const NodeId y = euler[Index(i)];
      ForEachDependent(*model_, y, [&](NodeId d) {
        if (!forest.Carried(y, d) || !forest.InSubtree(d, x)) MarkCostDirty(d);
      });
    }
  }
}

std::size_t Engine::MemoryBytes() const {
  std::size_t bytes =
      state_.met.capacity() + state_.node_feasible.capacity() + state_.has_solved_in.capacity() +
      state_.solved.capacity() + state_.disabled.capacity() + state_.arc_feasible.capacity() +
      state_.unmet_children.capacity() * sizeof(std::int32_t) + state_.done.capacity() +
      state_.active.capacity() + state_.feasible_count.capacity() * sizeof(std::int32_t) +
      cost_.capacity() * sizeof(double) + best_.capacity() * sizeof(ArcId) +
      heap_.capacity() * sizeof(int) + queued_.capacity() + lazy_.MemoryBytes();
  if (forest_) bytes += forest_->MemoryBytes();
  return bytes;
}

}  // namespace conchrc::planning
