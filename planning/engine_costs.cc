// Engine's remaining costs (engine.h, "Cost"): the DP over the topological order, its incremental
// propagation (eager, or lazy through the shift forest of cost_forest.h) and the range check that
// keeps the integer sums of cost_units.h from overflowing.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>

#include "planning/engine.h"
#include "planning/scratch_arena.h"

namespace conchrc::planning {

double Engine::ActionCost(ActionId id, AgentId agent) const {
  const Action& action = model_->action(id);
  if (cost_fn_) {
    if (const std::optional<double> cost = cost_fn_(*model_, id, agent)) return *cost;
  }
  for (std::size_t i = 0; i < action.agents.size(); ++i)
    if (action.agents[i] == agent) return action.agent_costs[i];
  return action.agent_costs.empty() ? 0.0 : action.agent_costs.front();
}

CostUnits Engine::RemainingArcUnits(ArcId a) const {
  const Arc& arc = model_->arc(a);
  // a refined arc whose lower graph's cost substitutes for its own has nothing of its own left
  // (it holds no actions: the lower graph's arcs do)
  if (arc.lower != kNone && model_->refined_arc_cost() == RefinedArcCost::kSubstitute) return 0;
  CostUnits total = UnitsOf(arc.cost);
  for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i) {
    if (state_.done[Index(i)]) continue;
    const Action& action = model_->action(i);
    CostUnits best = action.agents.empty() ? UnitsOf(ActionCost(i, kNone)) : kInfiniteUnits;
    for (AgentId agent : action.agents) best = std::min(best, UnitsOf(ActionCost(i, agent)));
    total = AddUnits(total, best);
  }
  return total;
}

double Engine::RemainingArcCost(ArcId a) const { return CostOf(RemainingArcUnits(a)); }

template <typename Cost>
CostUnits Engine::ArcValue(ArcId a, const Cost& cost) const {
  const Arc& arc = model_->arc(a);
  CostUnits total = RemainingArcUnits(a);
  if (arc.lower == kNone) {
    for (NodeId c : arc.children) total = AddUnits(total, cost(c));
  } else if (model_->refined_arc_cost() == RefinedArcCost::kSubstitute) {
    total = AddUnits(total, cost(model_->graph(arc.lower).root));
    for (NodeId c : arc.children) total = AddUnits(total, cost(c));
  } else {
    total = AddUnits(total, cost(model_->graph(arc.lower).root));
    for (NodeId c : arc.unmapped_children) total = AddUnits(total, cost(c));
  }
  return total;
}

template <typename Cost>
CostUnits Engine::ComputeCost(NodeId n, const Cost& cost, ArcId* best) const {
  *best = kNone;
  if (state_.met[Index(n)]) return 0;
  const Node& node = model_->node(n);
  if (node.mirror_of != kNone) {
    // a lower leaf counts its own cost when costs substitute (the upper child is counted by the
    // refined arc), else carries its upper child's cost; an entangled leaf only says whether its
    // source can still be met (its source graph's planner counts that work, once)
    if (!node.entangled && model_->refined_arc_cost() == RefinedArcCost::kSubstitute)
      return UnitsOf(node.cost);
    const CostUnits source = cost(node.mirror_of);
    return node.entangled && source != kInfiniteUnits ? 0 : source;
  }
  if (node.leaf || state_.has_solved_in[Index(n)]) return UnitsOf(node.cost);
  CostUnits value = kInfiniteUnits;
  for (ArcId a : node.in_arcs) {
    if (state_.disabled[Index(a)]) continue;
    const CostUnits v = ArcValue(a, cost);
    if (v < value) {
      value = v;
      *best = a;
    }
  }
  return AddUnits(UnitsOf(node.cost), value);
}

template <typename Cost>
CostUnits Engine::ComputeSlackCost(NodeId n, const Cost& cost, ArcId* best, SlackKeys* keys) const {
  *keys = SlackKeys{0, 0};  // held: R(n) does not move with its tree parent (constant, or B's)
  *best = kNone;
  if (state_.met[Index(n)]) return 0;
  const Node& node = model_->node(n);
  if (state_.has_solved_in[Index(n)]) return UnitsOf(node.cost);
  // the same minimum as ComputeCost (the first cheapest), and apart: A's (arcs that contain the
  // tree parent) and B's (the others), each the first cheapest of its side
  const CostForest& forest = *forest_;
  CostUnits value = kInfiniteUnits, with = kInfiniteUnits, without = kInfiniteUnits;
  std::size_t with_at = 0, without_at = 0;
  for (std::size_t i = 0; i < node.in_arcs.size(); ++i) {
    const ArcId a = node.in_arcs[i];
    if (state_.disabled[Index(a)]) continue;
    const CostUnits v = ArcValue(a, cost);
    if (v < value) {
      value = v;
      *best = a;
    }
    if (forest.carries(a)) {
      if (v < with) with = v, with_at = i;
    } else if (v < without) {
      without = v, without_at = i;
    }
  }
  if (value == kInfiniteUnits) {
    *keys = SlackKeys{};  // (reassigned when it becomes finite: the engine recomputes the subtree)
    return kInfiniteUnits;
  }
  const CostUnits own = UnitsOf(node.cost);
  if (with != value || (without == value && without_at < with_at)) return AddUnits(own, value);
  // attached: exact while R rises less than the slack (B's first on a tie: strictly less)
  keys->above = SlackTree::kNoSlack;
  keys->below = without == kInfiniteUnits ? SlackTree::kNoSlack
                                          : (without - with) - (without_at < with_at ? 1 : 0);
  return AddUnits(own, value);
}

CostUnits Engine::remaining_units() const {
  const Model& m = *model_;
  CostUnits total = 0;
  for (GraphId g : m.concurrent()) total = AddUnits(total, remaining_units(m.graph(g).root));
  if (m.graph(m.top()).role == GraphRole::kTermination)
    total = AddUnits(total, remaining_units(m.graph(m.top()).root));
  return total;
}

double Engine::remaining_cost() const { return CostOf(remaining_units()); }

std::vector<double> Engine::CostsFromScratch() const {
  std::vector<CostUnits> cost(model_->nodes().size(), kInfiniteUnits);
  const auto get = [&cost](NodeId v) { return cost[Index(v)]; };
  ArcId best = kNone;
  for (NodeId n : model_->topological_order()) cost[Index(n)] = ComputeCost(n, get, &best);
  std::vector<double> result(cost.size());
  for (std::size_t i = 0; i < cost.size(); ++i) result[i] = CostOf(cost[i]);
  return result;
}

void Engine::CheckCostRange(ScratchArena* scratch) const {
  // W(n) >= |R(n)| in every state, for the current action costs: the costliest alternative of
  // every node, with magnitudes, +infinity terms left out (they are kept apart from the sums).
  // The same recursion as ComputeCost, so every partial sum of R is bounded by some W.
  const Model& m = *model_;
  const bool substitute = m.refined_arc_cost() == RefinedArcCost::kSubstitute;
  const ScratchArena::Scope temporaries(*scratch);
  ScratchVector<double> bound(m.nodes().size(), 0.0, ScratchAllocator<double>(scratch));
  const auto finite = [](double cost) { return std::isinf(cost) ? 0.0 : std::fabs(cost); };
  const auto action_bound = [&](ActionId i) {
    const Action& action = m.action(i);
    double most = 0.0;
    const auto take = [&](AgentId agent) {
      const double cost = finite(ActionCost(i, agent));
      if (!(cost <= kMaxCost)) {  // (what UnitsOf would clamp)
        std::ostringstream message;
        message << "model '" << m.name() << "': action '" << m.QualifiedArcName(action.arc) << ':'
                << action.name << "' costs " << cost << ", beyond " << kMaxCost
                << " (planning/cost_units.h)";
        throw CostRangeError(message.str());
      }
      most = std::max(most, cost);
    };
    if (action.agents.empty()) take(kNone);
    for (AgentId agent : action.agents) take(agent);
    return most;
  };
  double total = 0.0;
  for (NodeId n : m.topological_order()) {
    const Node& node = m.node(n);
    double w = std::fabs(node.cost);
    if (node.mirror_of != kNone) {
      if (node.entangled) {
        w = 0.0;
      } else if (!substitute) {
        w = bound[Index(node.mirror_of)];
      }
    } else if (!node.leaf) {
      double most = 0.0;
      for (ArcId a : node.in_arcs) {
        const Arc& arc = m.arc(a);
        double v = 0.0;
        if (arc.lower == kNone || !substitute) v += std::fabs(arc.cost);
        for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i)
          v += action_bound(i);
        if (arc.lower != kNone) v += bound[Index(m.graph(arc.lower).root)];
        for (NodeId c : arc.lower != kNone && !substitute ? arc.unmapped_children : arc.children)
          v += bound[Index(c)];
        most = std::max(most, v);
      }
      w += most;
    }
    bound[Index(n)] = w;
    if (!(w <= kMaxRemainingCost)) {
      std::ostringstream message;
      message << "model '" << m.name() << "': the remaining cost of node '" << m.QualifiedName(n)
              << "' can reach " << w << " (its costliest alternatives), beyond "
              << kMaxRemainingCost
              << ": costs are kept exact as 64-bit integers of 1e-6 (planning/cost_units.h)";
      throw CostRangeError(message.str());
    }
  }
  for (GraphId g : m.concurrent()) total += bound[Index(m.graph(g).root)];
  if (m.graph(m.top()).role == GraphRole::kTermination)
    total += bound[Index(m.graph(m.top()).root)];
  if (!(total <= kMaxRemainingCost)) {
    std::ostringstream message;
    message << "model '" << m.name() << "': the remaining cost of the model can reach " << total
            << ", beyond " << kMaxRemainingCost
            << ": costs are kept exact as 64-bit integers of 1e-6 (planning/cost_units.h)";
    throw CostRangeError(message.str());
  }
}

void Engine::RefreshCosts() {
  // the temporary arrays (8 bytes a node for the range check's bounds, then for the lazy costs'
  // values, and LazyCosts::Reset's 12)
  const std::size_t nodes = model_->nodes().size();
  ScratchArena scratch(24 * nodes + 1024);
  CheckCostRange(
      &scratch);  // before anything changes: a refused hook leaves the costs as they were
  best_.assign(nodes, kNone);
  const auto fill = [&](auto& cost) {
    const auto get = [&cost](NodeId v) { return cost[Index(v)]; };
    std::vector<std::pair<std::int64_t, std::int64_t>> keys;
    if (forest_) keys.resize(forest_->slack_slots());
    for (NodeId n : model_->topological_order()) {
      ArcId best = kNone;
      if (forest_ && forest_->slack(n)) {
        SlackKeys k;
        cost[Index(n)] = ComputeSlackCost(n, get, &best, &k);
        keys[forest_->slack_begin(n)] = {k.below, k.above};
      } else {
        cost[Index(n)] = ComputeCost(n, get, &best);
      }
      best_[Index(n)] = best;
    }
    if (forest_) lazy_.slack().Build(keys);
  };
  if (forest_) {
    ScratchVector<CostUnits> cost(nodes, kInfiniteUnits, ScratchAllocator<CostUnits>(&scratch));
    fill(cost);
    lazy_.Reset(*forest_, cost, &scratch);  // the lazy costs are the only ones from now on
    cost_.clear();
    cost_.shrink_to_fit();
  } else {
    std::vector<CostUnits> cost(nodes, kInfiniteUnits);
    fill(cost);
    cost_ = std::move(cost);
  }
  heap_.clear();
  std::fill(queued_.begin(), queued_.end(), 0);
}

void Engine::SetActionCostFn(ActionCostFn fn) {
  ActionCostFn before = std::move(cost_fn_);
  cost_fn_ = std::move(fn);
  try {
    RefreshCosts();
  } catch (...) {
    cost_fn_ = std::move(before);
    throw;
  }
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
  const HugeVector<NodeId>& order = model_->topological_order();
  const auto get = [this](NodeId v) { return cost_[Index(v)]; };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const NodeId n = order[Index(heap_.back())];
    heap_.pop_back();
    queued_[Index(n)] = 0;
    ArcId best = kNone;
    const CostUnits value = ComputeCost(n, get, &best);
    best_[Index(n)] = best;
    if (value == cost_[Index(n)]) continue;
    cost_[Index(n)] = value;
    ForEachCostDependent(*model_, n, [&](NodeId d) { MarkCostDirty(d); });
  }
}

void Engine::MarkSlackBelow(NodeId x, bool all) {
  const CostForest& forest = *forest_;
  std::size_t k = forest.slack_begin(x) + (forest.slack(x) ? 1 : 0);
  const std::size_t end = forest.slack_end(x);
  while (k < end) {
    if (!all) k = lazy_.slack().FirstNegative(k, end);
    if (k == end) break;
    const NodeId d = forest.slack_node(k);
    MarkCostDirty(d);
    k = forest.slack_end(d);  // (what is below d is looked at again when d is recomputed)
  }
}

void Engine::PropagateLazyCosts() {
  const HugeVector<NodeId>& order = model_->topological_order();
  const CostForest& forest = *forest_;
  const auto get = [this, &forest](NodeId v) { return lazy_.Get(forest, v); };
  while (!heap_.empty()) {
    std::pop_heap(heap_.begin(), heap_.end(), std::greater<>());
    const NodeId x = order[Index(heap_.back())];
    heap_.pop_back();
    queued_[Index(x)] = 0;
    ArcId best = kNone;
    const bool slack = forest.slack(x);
    SlackKeys keys;
    const CostUnits value =
        slack ? ComputeSlackCost(x, get, &best, &keys) : ComputeCost(x, get, &best);
    best_[Index(x)] = best;
    const CostUnits before = get(x);
    if (value == before && !lazy_.Cancels(x)) {
      if (slack) {
        lazy_.slack().Assign(forest.slack_begin(x), keys.below, keys.above);
        // x may have been found with its subtree skipped; at +infinity, all of it (what is
        // below may have a finite alternative)
        MarkSlackBelow(x, value == kInfiniteUnits);
      }
      continue;
    }
    // x's subtree shifts with it; what its tree paths do not carry is recomputed
    lazy_.Set(forest, x, value);
    if (before != kInfiniteUnits && value != kInfiniteUnits) {
      lazy_.slack().Shift(forest.slack_begin(x), forest.slack_end(x), value - before);
    }
    if (slack) lazy_.slack().Assign(forest.slack_begin(x), keys.below, keys.above);
    if (before == kInfiniteUnits) {
      // back from +infinity (a lower root met by reporting its refined arc solved): the best
      // arcs of the subtree were left when it became infinite, so recompute all of it (rare)
      const HugeVector<NodeId>& euler = forest.order();
      for (int i = forest.begin(x) + 1; i < forest.end(x); ++i) MarkCostDirty(euler[Index(i)]);
    } else {
      // the shift is exact up to the partially attached nodes whose keys ran out; to +infinity,
      // up to every partially attached node (its other alternatives may be finite)
      MarkSlackBelow(x, value == kInfiniteUnits);
    }
    if (!forest.overflow(x)) {
      for (NodeId d : forest.notify(x)) MarkCostDirty(d);
      continue;
    }
    const HugeVector<NodeId>& euler = forest.order();
    for (int i = forest.begin(x); i < forest.end(x); ++i) {
      const NodeId y = euler[Index(i)];
      ForEachCostDependent(*model_, y, [&](NodeId d) {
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
      cost_.capacity() * sizeof(CostUnits) + best_.capacity() * sizeof(ArcId) +
      heap_.capacity() * sizeof(int) + queued_.capacity() + lazy_.MemoryBytes();
  if (forest_) bytes += forest_->MemoryBytes();
  return bytes;
}

}  // namespace conchrc::planning
