#include "planning/traversal.h"

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <iterator>
#include <sstream>
#include <utility>

namespace conchrc::planning {
namespace {

// A set of ids (>= 0) for the walks below: open addressing in one array that starts small and
// doubles at half load. The walks visit from a handful of nodes (a table chain's 8 suggestions)
// to most of the graph (a random graph's cheapest derivation can be a 66,000-node chain above
// its first feasible node); std::unordered_set's allocation per id made the long walks 2x slower,
// a bitmap over all nodes would cost the short ones a pass over n.
class IdSet {
 public:
  // True if id was not in the set.
  bool Insert(std::int32_t id) {
    if (2 * (size_ + 1) > slots_.size()) Grow();
    std::size_t i = SlotOf(id);
    while (slots_[i] >= 0) {
      if (slots_[i] == id) return false;
      i = (i + 1) & (slots_.size() - 1);
    }
    slots_[i] = id;
    ++size_;
    return true;
  }

 private:
  std::size_t SlotOf(std::int32_t id) const {
    // Fibonacci hashing onto the table's power-of-two size
    return static_cast<std::size_t>(
        (static_cast<std::uint64_t>(static_cast<std::uint32_t>(id)) * 0x9E3779B97F4A7C15ull) >>
        shift_);
  }
  void Grow() {
    std::vector<std::int32_t> old = std::move(slots_);
    const std::size_t capacity = old.empty() ? 64 : 2 * old.size();
    slots_.assign(capacity, -1);
    shift_ = 64;
    for (std::size_t c = capacity; c > 1; c >>= 1) --shift_;
    for (std::int32_t id : old) {
      if (id < 0) continue;
      std::size_t i = SlotOf(id);
      while (slots_[i] >= 0) i = (i + 1) & (capacity - 1);
      slots_[i] = id;
    }
  }
  std::vector<std::int32_t> slots_;
  std::size_t size_ = 0;
  int shift_ = 64;
};

}  // namespace

const char* ToString(StepKind kind) {
  switch (kind) {
    case StepKind::kMeetNode:
      return "meet";
    case StepKind::kSolveArc:
      return "solve";
    case StepKind::kDoAction:
      return "do";
    case StepKind::kWait:
      return "wait";
  }
  return "?";
}

std::vector<Step> Suggest(const Engine& engine, GraphId g, std::size_t limit) {
  std::vector<Step> steps;
  const Model& m = engine.model();
  IdSet visited;
  std::vector<NodeId> stack{m.graph(g).root};
  while (!stack.empty() && steps.size() < limit) {
    const NodeId n = stack.back();
    stack.pop_back();
    if (engine.met(n) || !visited.Insert(n)) continue;
    const Node& node = m.node(n);
    if (engine.feasible(n)) {
      steps.push_back(Step{StepKind::kMeetNode, node.graph, n, kNone, kNone, kNone, {}});
      continue;
    }
    if (node.mirror_of != kNone) {
      if (node.entangled) {
        steps.push_back(Step{StepKind::kWait, node.graph, n, kNone, kNone, node.mirror_of, {}});
      } else {
        stack.push_back(node.mirror_of);  // a lower leaf: the upper child has to be met first
      }
      continue;
    }
    const ArcId a = engine.best_arc(n);
    if (a == kNone) continue;  // a leaf of an inactive graph, a dead node, or fed by a solved arc
    const Arc& arc = m.arc(a);
    if (engine.arc_feasible(a)) {
      if (arc.lower != kNone) {
        stack.push_back(m.graph(arc.lower).root);
      } else if (arc.action_count == 0) {
        steps.push_back(Step{StepKind::kSolveArc, arc.graph, kNone, a, kNone, kNone, {}});
      } else {
        for (ActionId i = arc.first_action;
             i < arc.first_action + arc.action_count && steps.size() < limit; ++i) {
          if (engine.done(i)) continue;
          const Action& action = m.action(i);
          bool ready = true;
          for (int p : action.predecessors) ready = ready && engine.done(arc.first_action + p);
          if (!ready) continue;
          Step step{StepKind::kDoAction, arc.graph, kNone, a, i, kNone, {}};
          for (AgentId agent : action.agents)
            step.agents.push_back({agent, engine.ActionCost(i, agent)});
          std::stable_sort(
              step.agents.begin(), step.agents.end(),
              [](const AgentOption& x, const AgentOption& y) { return x.cost < y.cost; });
          steps.push_back(std::move(step));
        }
      }
      continue;
    }
    // not feasible yet: its children (or, for an enabled refined arc, its lower graph) come first
    if (arc.lower != kNone && engine.active(arc.lower)) {
      stack.push_back(m.graph(arc.lower).root);
    } else {
      stack.insert(stack.end(), arc.children.rbegin(), arc.children.rend());  // first on top
    }
  }
  return steps;
}

std::vector<Step> SuggestUpTo(const Engine& engine, std::size_t limit) {
  const Model& m = engine.model();
  std::vector<Step> steps;
  for (GraphId g : m.concurrent()) {
    if (steps.size() >= limit) break;
    std::vector<Step> more = Suggest(engine, g, limit - steps.size());
    steps.insert(steps.end(), std::make_move_iterator(more.begin()),
                 std::make_move_iterator(more.end()));
  }
  if (steps.size() < limit && m.graph(m.top()).role == GraphRole::kTermination) {
    for (Step& step : Suggest(engine, m.top(), limit - steps.size()))
      if (step.kind != StepKind::kWait) steps.push_back(std::move(step));
  }
  return steps;
}

PathSummary SelectedPath(const Engine& engine, GraphId g) {
  PathSummary path;
  const Model& m = engine.model();
  IdSet seen_nodes;
  IdSet seen_arcs;
  std::vector<NodeId> stack{m.graph(g).root};
  bool dead = false;
  while (!stack.empty()) {
    const NodeId n = stack.back();
    stack.pop_back();
    if (engine.met(n) || !seen_nodes.Insert(n)) continue;
    const Node& node = m.node(n);
    if (node.mirror_of != kNone &&
        (node.entangled || m.refined_arc_cost() == RefinedArcCost::kAdditive)) {
      stack.push_back(node.mirror_of);
      continue;
    }
    path.nodes.push_back(n);  // (a lower leaf counts its own cost when costs substitute)
    path.cost += node.cost;
    if (node.leaf || engine.state().has_solved_in[static_cast<std::size_t>(n)]) continue;
    const ArcId a = engine.best_arc(n);
    if (a == kNone) {
      dead = true;
      continue;
    }
    if (!seen_arcs.Insert(a)) continue;
    path.arcs.push_back(a);
    path.cost += engine.RemainingArcCost(a);
    const Arc& arc = m.arc(a);
    if (arc.lower != kNone) {
      stack.push_back(m.graph(arc.lower).root);
      const bool all = m.refined_arc_cost() == RefinedArcCost::kSubstitute;
      for (NodeId c : all ? arc.children : arc.unmapped_children) stack.push_back(c);
    } else {
      for (NodeId c : arc.children) stack.push_back(c);
    }
  }
  if (dead) path.cost = kInfinity;
  return path;
}

std::string Describe(const Model& m, const Step& step) {
  std::ostringstream out;
  out << ToString(step.kind) << ' ';
  switch (step.kind) {
    case StepKind::kMeetNode:
      out << '"' << m.QualifiedName(step.node) << '"';
      break;
    case StepKind::kSolveArc:
      out << '"' << m.QualifiedArcName(step.arc) << '"';
      break;
    case StepKind::kDoAction: {
      out << '"' << m.QualifiedArcName(step.arc) << "\" \"" << m.action(step.action).name << '"';
      if (!step.agents.empty()) {
        out << " by " << m.agent(step.agents.front().agent).name << " (cost "
            << step.agents.front().cost << ")";
        if (step.agents.size() > 1) {
          out << ", or";
          for (std::size_t i = 1; i < step.agents.size(); ++i)
            out << ' ' << m.agent(step.agents[i].agent).name << " (" << step.agents[i].cost << ")";
        }
      }
      break;
    }
    case StepKind::kWait:
      out << '"' << m.QualifiedName(step.node) << "\" for \"" << m.QualifiedName(step.waits_for)
          << '"';
      break;
  }
  return out.str();
}

}  // namespace conchrc::planning
