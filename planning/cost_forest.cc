#include "planning/cost_forest.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>

#include "planning/scratch_arena.h"

namespace conchrc::planning {

namespace {

// Calls fn(t) for every cost term t of V(a) (engine.h): the children of an unrefined arc; the
// lower root and the children (substitution) or the unmapped children (additive) of a refined one.
template <typename Fn>
void ForEachTerm(const Model& model, ArcId a, Fn&& fn) {
  const Arc& arc = model.arc(a);
  if (arc.lower == kNone) {
    for (NodeId c : arc.children) fn(c);
    return;
  }
  fn(model.graph(arc.lower).root);
  const bool substitute = model.refined_arc_cost() == RefinedArcCost::kSubstitute;
  for (NodeId c : substitute ? arc.children : arc.unmapped_children) fn(c);
}

// How far up a term's tree path the parent choice looks for a candidate (bounded: the choice
// stays O(1) per term; a candidate further up is simply not taken).
constexpr int kWalk = 4;
// A partial parent (AttachPartially): how many candidates are tried (the nearest first), and how
// far a term counted as not carried is searched for the candidate among its tree ancestors
// (beyond that the candidate is refused: the load stays O(1) per alternative).
constexpr std::size_t kPartialCandidates = 8;
constexpr int kAncestorWalk = 32;

}  // namespace

bool CostForest::Reaches(NodeId t, NodeId u) const {
  for (int step = 0; step <= kWalk && t != kNone; ++step, t = parent_[Index(t)])
    if (t == u) return true;
  return false;
}

bool CostForest::Independent(const Model& model, NodeId t, NodeId u) const {
  for (int step = 0; step <= kAncestorWalk; ++step, t = parent_[Index(t)]) {
    if (t == kNone || model.rank(t) < model.rank(u)) return true;  // (ancestors rank lower)
    if (t == u) return false;
  }
  return false;
}

void CostForest::AttachPartially(const Model& model, NodeId d) {
  const Node& node = model.node(d);
  std::vector<NodeId> candidates;
  for (ArcId a : node.in_arcs) {
    ForEachTerm(model, a, [&](NodeId t) {
      for (int step = 0; step <= kWalk && t != kNone; ++step, t = parent_[Index(t)])
        candidates.push_back(t);
    });
  }
  std::sort(candidates.begin(), candidates.end(),
            [&](NodeId a, NodeId b) { return model.rank(a) > model.rank(b); });
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  if (candidates.size() > kPartialCandidates) candidates.resize(kPartialCandidates);
  for (NodeId u : candidates) {
    bool valid = true;
    int with = 0, without = 0;
    for (ArcId a : node.in_arcs) {
      int carried = 0;
      ForEachTerm(model, a, [&](NodeId t) {
        if (Reaches(t, u)) {
          ++carried;
        } else if (!Independent(model, t, u)) {
          valid = false;  // it may move with u without being counted
        }
      });
      if (carried > 1) valid = false;
      if (!valid) break;
      ++(carried == 1 ? with : without);
    }
    if (!valid || with == 0 || without == 0) continue;
    parent_[Index(d)] = u;
    slack_[Index(d)] = 1;
    ++attached_;
    ++partial_;
    for (ArcId a : node.in_arcs) {
      int carried = 0;
      ForEachTerm(model, a, [&](NodeId t) { carried += Reaches(t, u) ? 1 : 0; });
      carries_[Index(a)] = carried == 1 ? 1 : 0;
    }
    return;
  }
}

CostForest::CostForest(const Model& model) {
  const std::size_t n = model.nodes().size();
  // the temporary arrays below (about 28 bytes a node, and the notification sets' entries)
  ScratchArena scratch(64 * n + 4096);
  const ScratchAllocator<std::uint32_t> u32s(&scratch);
  parent_.assign(n, kNone);
  slack_.assign(n, 0);
  carries_.assign(model.arcs().size(), 0);
  const auto reaches = [this](NodeId t, NodeId u) { return Reaches(t, u); };
  // 1. shift parents, in topological order (a term's own parent is known before it is used)
  std::vector<NodeId> candidates;
  for (NodeId d : model.topological_order()) {
    const Node& node = model.node(d);
    if (node.leaf || node.mirror_of != kNone || node.in_arcs.empty()) continue;
    candidates.clear();
    ForEachTerm(model, node.in_arcs.front(), [&](NodeId t) {
      for (int step = 0; step <= kWalk && t != kNone; ++step, t = parent_[Index(t)])
        candidates.push_back(t);
    });
    std::sort(candidates.begin(), candidates.end(),
              [&](NodeId a, NodeId b) { return model.rank(a) > model.rank(b); });
    candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
    for (NodeId u : candidates) {
      bool valid = true;
      for (ArcId a : node.in_arcs) {
        int carried = 0;
        ForEachTerm(model, a, [&](NodeId t) {
          if (reaches(t, u)) {
            ++carried;
          } else if (model.rank(t) > model.rank(u)) {
            valid = false;  // it might depend on u
          }
        });
        if (carried != 1) valid = false;
        if (!valid) break;
      }
      if (valid) {
        parent_[Index(d)] = u;
        ++attached_;
        break;
      }
    }
    if (parent_[Index(d)] == kNone && node.in_arcs.size() > 1) AttachPartially(model, d);
  }
  // 2. Euler intervals (iterative: trees can be a million nodes deep)
  // (tree children as CSR of 32-bit offsets: fewer than n tree edges)
  ScratchVector<std::uint32_t> child_begin(n + 1, 0, u32s);
  for (std::size_t v = 0; v < n; ++v)
    if (parent_[v] != kNone) ++child_begin[Index(parent_[v]) + 1];
  for (std::size_t v = 0; v < n; ++v) child_begin[v + 1] += child_begin[v];
  ScratchVector<NodeId> children(child_begin[n], ScratchAllocator<NodeId>(&scratch));
  {
    ScratchVector<std::uint32_t> fill(child_begin.begin(), child_begin.end() - 1, u32s);
    for (std::size_t v = 0; v < n; ++v)
      if (parent_[v] != kNone) children[fill[Index(parent_[v])]++] = static_cast<NodeId>(v);
  }
  begin_.assign(n, 0);
  end_.assign(n, 0);
  order_.clear();
  order_.reserve(n);
  ScratchVector<std::pair<NodeId, std::uint32_t>> stack{
      ScratchAllocator<std::pair<NodeId, std::uint32_t>>(&scratch)};
  stack.reserve(n);  // (every node at most once on it)
  for (std::size_t root = 0; root < n; ++root) {
    if (parent_[root] != kNone) continue;
    stack.emplace_back(static_cast<NodeId>(root), child_begin[root]);
    begin_[root] = static_cast<int>(order_.size());
    order_.push_back(static_cast<NodeId>(root));
    while (!stack.empty()) {
      auto& [v, next] = stack.back();
      if (next == child_begin[Index(v) + 1]) {
        end_[Index(v)] = static_cast<int>(order_.size());
        stack.pop_back();
        continue;
      }
      const NodeId c = children[next++];
      begin_[Index(c)] = static_cast<int>(order_.size());
      order_.push_back(c);
      stack.emplace_back(c, child_begin[Index(c)]);
    }
  }
  // partially attached nodes in Euler order (slack slots; none: no prefix array either)
  slack_prefix_.clear();
  slack_nodes_.clear();
  if (partial_ > 0) {
    slack_prefix_.assign(n + 1, 0);
    for (std::size_t i = 0; i < n; ++i) {
      const bool slack = slack_[Index(order_[i])] != 0;
      slack_prefix_[i + 1] = slack_prefix_[i] + (slack ? 1 : 0);
      if (slack) slack_nodes_.push_back(order_[i]);
    }
  }
  // 3. notification sets, children before parents (decreasing rank). An entry (d, side): d reads
  // a node of the subtree through an edge its tree path does not carry (side), or d is outside
  // the subtree (its entry is dropped by the ancestor whose subtree holds d).
  // (one flat array of the final sets, in the order they are made, instead of a vector per node:
  // at 10^5 nodes those were 100,000 allocations of the load)
  overflow_.assign(n, 0);
  // every finished set, in the order made; where node v's set is in it; the set being made
  ScratchVector<std::pair<NodeId, bool>> sets{ScratchAllocator<std::pair<NodeId, bool>>(&scratch)};
  ScratchVector<std::uint32_t> set_at(n, 0, u32s), set_size(n, 0, u32s);
  std::vector<std::pair<NodeId, bool>> set;
  const HugeVector<NodeId>& topo = model.topological_order();
  for (auto it = topo.rbegin(); it != topo.rend(); ++it) {
    const NodeId x = *it;
    set.clear();
    auto add = [&](NodeId d, bool side) {
      for (auto& entry : set) {
        if (entry.first == d) {
          entry.second = entry.second || side;
          return;
        }
      }
      set.emplace_back(d, side);
    };
    ForEachCostDependent(model, x, [&](NodeId d) {
      if (!Carried(x, d)) {
        add(d, true);
      } else if (!InSubtree(d, x)) {
        add(d, false);
      }
    });
    for (std::size_t k = child_begin[Index(x)];
         k < child_begin[Index(x) + 1] && !overflow_[Index(x)]; ++k) {
      const NodeId c = children[k];
      if (overflow_[Index(c)] || set.size() > kNotifyCap) {
        overflow_[Index(x)] = 1;
        break;
      }
      for (std::uint32_t e = set_at[Index(c)]; e < set_at[Index(c)] + set_size[Index(c)]; ++e) {
        const auto [d, side] = sets[e];
        if (side || !InSubtree(d, x)) add(d, side);
      }
    }
    if (set.size() > kNotifyCap) overflow_[Index(x)] = 1;
    if (overflow_[Index(x)]) continue;  // (an empty set)
    // (the union does not depend on the order of the children's entries: sorted once, here)
    std::sort(set.begin(), set.end());
    set_at[Index(x)] = static_cast<std::uint32_t>(sets.size());
    set_size[Index(x)] = static_cast<std::uint32_t>(set.size());
    sets.insert(sets.end(), set.begin(), set.end());
  }
  notify_begin_.assign(n + 1, 0);
  for (std::size_t v = 0; v < n; ++v) notify_begin_[v + 1] = notify_begin_[v] + set_size[v];
  notify_.resize(notify_begin_[n]);
  for (std::size_t v = 0; v < n; ++v) {
    for (std::uint32_t k = 0; k < set_size[v]; ++k)
      notify_[notify_begin_[v] + k] = sets[set_at[v] + k].first;
  }
}

std::size_t CostForest::MemoryBytes() const {
  return parent_.capacity() * sizeof(NodeId) + (begin_.capacity() + end_.capacity()) * sizeof(int) +
         order_.capacity() * sizeof(NodeId) + overflow_.capacity() +
         notify_begin_.capacity() * sizeof(std::uint32_t) + notify_.capacity() * sizeof(NodeId) +
         slack_.capacity() + carries_.capacity() + slack_prefix_.capacity() * sizeof(int) +
         slack_nodes_.capacity() * sizeof(NodeId);
}

// ---------------------------------------------------------------------------------------------

// A node's R is the pair (sum of the finite parts, sum of the infinite counts) of F along its
// tree path: +infinity when the count is positive. F of an ordinary node is (F, 0) or, for an
// infinite F, (0, 1). A node whose R is set finite while its tree parent's is infinite (a lower
// root met by reporting its refined arc solved, while an unmet node below it is dead) gets the
// count that cancels its parent's; its parent never changes again (that lower graph is inactive
// for good), so the pair stays exact.
void LazyCosts::Reset(const CostForest& forest, std::span<const CostUnits> cost,
                      ScratchArena* scratch) {
  const ScratchArena::Scope temporaries(*scratch);
  const std::size_t n = cost.size();
  own_.assign(n, 0);
  own_count_.assign(n, 0);
  sum_.assign(n + 1, 0);
  inf_.assign(n + 1, 0);
  // per Euler position: the path's pair
  ScratchVector<std::uint64_t> finite(n, 0, ScratchAllocator<std::uint64_t>(scratch));
  ScratchVector<std::int32_t> infinite(n, 0, ScratchAllocator<std::int32_t>(scratch));
  const HugeVector<NodeId>& order = forest.order();
  for (std::size_t i = 0; i < n; ++i) {  // parents come before their children
    const NodeId v = order[i];
    const std::size_t vi = static_cast<std::size_t>(v);
    const NodeId p = forest.parent(v);
    const std::uint64_t base_finite =
        p == kNone ? 0 : finite[static_cast<std::size_t>(forest.begin(p))];
    const std::int32_t base_count =
        p == kNone ? 0 : infinite[static_cast<std::size_t>(forest.begin(p))];
    if (cost[vi] == kInfiniteUnits) {
      own_[vi] = 0;
      own_count_[vi] = 1;
    } else {
      own_[vi] = static_cast<std::uint64_t>(cost[vi]) - base_finite;
      own_count_[vi] = -base_count;
    }
    finite[i] = base_finite + own_[vi];
    infinite[i] = base_count + own_count_[vi];
  }
  // Fenwick trees of the differences between consecutive positions, built in linear time
  for (std::size_t i = 1; i <= n; ++i) {
    sum_[i] += finite[i - 1] - (i > 1 ? finite[i - 2] : 0);
    inf_[i] += infinite[i - 1] - (i > 1 ? infinite[i - 2] : 0);
    const std::size_t up = i + (i & (~i + 1));
    if (up <= n) {
      sum_[up] += sum_[i];
      inf_[up] += inf_[i];
    }
  }
}

std::pair<std::uint64_t, std::int32_t> LazyCosts::Path(const CostForest& forest, NodeId n) const {
  std::uint64_t finite = 0;
  std::int32_t infinite = 0;
  for (std::size_t i = static_cast<std::size_t>(forest.begin(n)) + 1; i > 0; i &= i - 1) {
    finite += sum_[i];
    infinite += inf_[i];
  }
  return {finite, infinite};
}

CostUnits LazyCosts::Get(const CostForest& forest, NodeId n) const {
  const auto [finite, infinite] = Path(forest, n);
  return infinite > 0 ? kInfiniteUnits : static_cast<CostUnits>(finite);
}

void LazyCosts::Add(std::size_t position, std::uint64_t finite, std::int32_t infinite) {
  for (std::size_t i = position + 1; i < sum_.size(); i += i & (~i + 1)) {
    sum_[i] += finite;
    inf_[i] += infinite;
  }
}

void LazyCosts::Set(const CostForest& forest, NodeId x, CostUnits value) {
  const std::size_t xi = static_cast<std::size_t>(x);
  const NodeId p = forest.parent(x);
  std::uint64_t own = 0;
  std::int32_t count = 1;
  if (value != kInfiniteUnits) {
    const auto [base_finite, base_count] =
        p == kNone ? std::pair<std::uint64_t, std::int32_t>{0, 0} : Path(forest, p);
    own = static_cast<std::uint64_t>(value) - base_finite;
    count = -base_count;
  }
  const std::uint64_t finite_delta = own - own_[xi];
  const std::int32_t count_delta = count - own_count_[xi];
  if (finite_delta == 0 && count_delta == 0) return;
  own_[xi] = own;
  own_count_[xi] = count;
  Add(static_cast<std::size_t>(forest.begin(x)), finite_delta, count_delta);
  Add(static_cast<std::size_t>(forest.end(x)), std::uint64_t{0} - finite_delta, -count_delta);
}

std::size_t LazyCosts::MemoryBytes() const {
  return (own_.capacity() + sum_.capacity()) * sizeof(std::uint64_t) +
         (own_count_.capacity() + inf_.capacity()) * sizeof(std::int32_t) + slack_.MemoryBytes();
}

}  // namespace conchrc::planning
