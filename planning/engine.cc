#include "planning/engine.h"

#include <algorithm>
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
  const std::string name = model_->QualifiedArcName(a) + ":" + std::string(action.name);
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
      return Reject(EventStatus::kOutOfOrder,
                    "action '" + name + "' must wait for '" +
                        std::string(model_->action(arc.first_action + p).name) + "'");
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

}  // namespace conchrc::planning
