// Lazy remaining costs over a static "shift forest" of a Model (EngineOptions::lazy_costs).
//
// Why: an event that changes the remaining cost R (engine.h) of a node low in a long chain
// changes R of every node above it (a 33,000-leg table assembly once its frontier moves: every
// later stage; a deep hierarchy: every layer). Recomputing them one by one costs time
// proportional to the number of ancestors. Most of those changes are pure shifts: every
// alternative of the ancestor contains the changed value exactly once, so the ancestor moves by the
// same amount and its best hyper-arc stays. This structure applies such shifts lazily.
//
// Shift parent p(d) of a node d: an input u of R(d) such that, for EVERY hyper-arc h into d,
// exactly one cost term t of V(h) (a child; the lower root and children of a refined arc) is u or
// has u on its own tree path (so R(t) = R(u) + something independent of R(u)), and every other term
// has a lower topological rank than u (so it cannot depend on R(u)). Then
//    R(d) = R(p(d)) + F(d),   F(d) independent of R(p(d)),
// and R(v) is the sum of F over v's path to its tree root. Among valid inputs the one of highest
// rank (the nearest) is taken; leaves, mirrors and nodes without a valid input are tree roots
// (F = R). A met node, or one fed by a solved arc, has a constant R; its p(d) is met then too
// (every alternative contains p(d), and an arc is solved only with its children met), so R(p) = 0
// for good and F(d) = R(d) stays exact.
//
// R is kept in two Fenwick trees over the forest's Euler tour (range add on a subtree, point query
// at a node: O(log n)): the finite part of the sum, and the number of +infinity F on the path.
// When F(x) changes, every node of x's subtree shifts implicitly; what must be recomputed is
// notify(x): the nodes d with an input y in x's subtree whose shift d's tree path does not carry
// (y is not in the subtree of p(d), or d is outside x's subtree). These sets are precomputed,
// bounded by kNotifyCap; beyond it (overflow(x)) the engine scans x's subtree instead.
//
// Slack (partial attachment): a node d without such an input but with several alternatives is
// attached to an input u that the alternatives A (some, not all) each contain exactly once, when
// every other term, of A and of the rest B, is provably not below u in the forest (so it does not
// move with u): the nearest such u of at most kPartialCandidates. While A's cheapest stays the
// cheapest of all (first in in_arcs order on a tie), R(d) = R(u) + F(d) exactly, and a rise of R(u)
// eats d's slack, (c(d) + min over B of V) - R(d). When B's is the cheapest (or R(d) is constant:
// d met, or fed by a solved arc), d is "held": R(d) does not move with u, so any shift of u must be
// undone at d. Both cases are two keys per partially attached node in a SlackTree (slack_tree.h)
// over the Euler order, shifted with every subtree: a shift is exact until a key is negative, and
// then only the topmost such nodes of the shifted subtree are recomputed (a held node absorbs the
// shift, so what is above it does not move). This is what keeps an event deep in a hierarchy from
// recomputing every layer above it: each layer's refined-arc parent is attached to its lower
// root while the lower graph is its cheapest alternative, and the flat alternative is its slack.
//
// Cost of an event: O((k + 1) log n) where k is the number of nodes whose F changes (the nodes the
// event touches, the alternatives whose minimum may switch, the partially attached nodes whose
// slack runs out or that hold, and the boundary of each subtree), NOT the number of ancestors whose
// R shifts. Values equal the from-scratch DP exactly: costs are
// integers of 1e-6 (cost_units.h), and the Fenwick sums are taken modulo 2^64 (unsigned), which
// is exact whenever the true value fits in 64 bits, as the engine's range check guarantees.
#ifndef CONCHRC_PLANNING_COST_FOREST_H_
#define CONCHRC_PLANNING_COST_FOREST_H_

#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "planning/cost_units.h"
#include "planning/model.h"
#include "planning/scratch_arena.h"
#include "planning/slack_tree.h"

namespace conchrc::planning {

// Calls fn(d) for every node d whose remaining cost reads node n's remaining cost (the engine's
// cost dependencies: parents of the arcs n is a cost term of, the parent of the arc whose lower
// root n is, the nodes mirroring n).
template <typename Fn>
void ForEachCostDependent(const Model& model, NodeId n, Fn&& fn) {
  const Node& node = model.node(n);
  const bool substitute = model.refined_arc_cost() == RefinedArcCost::kSubstitute;
  for (ArcId a : node.out_arcs) {
    const Arc& arc = model.arc(a);
    if (arc.lower == kNone || substitute) {
      fn(arc.parent);
      continue;
    }
    for (NodeId c : arc.unmapped_children) {
      if (c == n) {
        fn(arc.parent);
        break;
      }
    }
  }
  if (node.refined_root_of != kNone) fn(model.arc(node.refined_root_of).parent);
  for (NodeId mirror : node.mirrors) fn(mirror);
}

// The static part: shift parents, Euler intervals and notification sets. Immutable; shared by
// copies of an Engine.
class CostForest {
 public:
  static constexpr std::size_t kNotifyCap = 32;

  explicit CostForest(const Model& model);

  NodeId parent(NodeId n) const { return parent_[Index(n)]; }
  // Euler interval [begin, end) of n's subtree; order()[begin(n)] == n.
  int begin(NodeId n) const { return begin_[Index(n)]; }
  int end(NodeId n) const { return end_[Index(n)]; }
  const HugeVector<NodeId>& order() const { return order_; }
  bool InSubtree(NodeId y, NodeId x) const {
    return begin_[Index(x)] <= begin_[Index(y)] && begin_[Index(y)] < end_[Index(x)];
  }
  // The edge y -> d (d's cost reads y's) is carried when d's tree path shifts with y: y is in
  // the subtree of p(d).
  bool Carried(NodeId y, NodeId d) const {
    const NodeId p = parent_[Index(d)];
    return p != kNone && InSubtree(y, p);
  }
  bool overflow(NodeId x) const { return overflow_[Index(x)] != 0; }
  std::span<const NodeId> notify(NodeId x) const {
    const std::size_t from = notify_begin_[Index(x)], to = notify_begin_[Index(x) + 1];
    return std::span<const NodeId>(notify_.data() + from, to - from);
  }
  // Partially attached nodes (see "Slack"): slack(n); arc a into such a node contains its parent
  // (carries(a)); slots [slack_begin(n), slack_end(n)) are the partially attached nodes of n's
  // subtree in Euler order (slot slack_begin(n) is n's own when slack(n)), slack_node(k) slot k's.
  bool slack(NodeId n) const { return slack_[Index(n)] != 0; }
  bool carries(ArcId a) const { return carries_[Index(a)] != 0; }
  std::size_t slack_begin(NodeId n) const {
    return slack_prefix_.empty() ? 0 : static_cast<std::size_t>(slack_prefix_[Index(begin(n))]);
  }
  std::size_t slack_end(NodeId n) const {
    return slack_prefix_.empty() ? 0 : static_cast<std::size_t>(slack_prefix_[Index(end(n))]);
  }
  NodeId slack_node(std::size_t k) const { return slack_nodes_[k]; }
  std::size_t slack_slots() const { return slack_nodes_.size(); }
  // Nodes with a shift parent, and of them the partially attached (statistics).
  std::size_t attached() const { return attached_; }
  std::size_t partial() const { return partial_; }
  std::size_t MemoryBytes() const;

 private:
  template <typename Id>
  static std::size_t Index(Id id) {
    return static_cast<std::size_t>(id);
  }
  bool Reaches(NodeId t, NodeId u) const;  // u is t or one of its first kWalk tree ancestors
  bool Independent(const Model& model, NodeId t, NodeId u) const;  // u is surely not above t
  void AttachPartially(const Model& model, NodeId d);
  HugeVector<NodeId> parent_;
  HugeVector<std::uint8_t> slack_;    // per node
  HugeVector<std::uint8_t> carries_;  // per arc
  HugeVector<int> slack_prefix_;      // per Euler position (n + 1): slack nodes before it
  HugeVector<NodeId> slack_nodes_;
  std::size_t partial_ = 0;
  HugeVector<int> begin_, end_;
  HugeVector<NodeId> order_;
  HugeVector<std::uint8_t> overflow_;
  HugeVector<std::uint32_t> notify_begin_;  // CSR offsets, size n + 1 (at most 33 n entries)
  HugeVector<NodeId> notify_;
  std::size_t attached_ = 0;
};

// The dynamic part: R of every node as Fenwick sums of F along tree paths. Cheap to copy
// (three vectors), so Engine copies stay cheap "what if" states.
class LazyCosts {
 public:
  // Sets every node's R (cost[n]; kInfiniteUnits allowed) for the given forest; its temporary
  // arrays are in *scratch.
  void Reset(const CostForest& forest, std::span<const CostUnits> cost, ScratchArena* scratch);
  CostUnits Get(const CostForest& forest, NodeId n) const;
  // Sets F(x) so that R(x) becomes `value` (R of x's tree parent unchanged); the subtree shifts.
  void Set(const CostForest& forest, NodeId x, CostUnits value);
  // x's F cancels the +infinity of its tree parent's path (set finite while that was infinite):
  // when the parent has come back since, Get(x) may be stale (the engine recomputes x).
  bool Cancels(NodeId x) const { return own_count_[static_cast<std::size_t>(x)] < 0; }
  // The partially attached nodes' keys, slot k for forest.slack_node(k) (kept by the engine: it
  // knows the alternatives; Set does not shift them).
  SlackTree& slack() { return slack_; }
  const SlackTree& slack() const { return slack_; }
  std::size_t MemoryBytes() const;

 private:
  // finite parts in wrapping unsigned arithmetic (exact modulo 2^64, see above)
  std::pair<std::uint64_t, std::int32_t> Path(const CostForest& forest, NodeId n) const;
  void Add(std::size_t position, std::uint64_t finite, std::int32_t infinite);
  HugeVector<std::uint64_t> own_;       // F per node: finite part
  HugeVector<std::int32_t> own_count_;  // F per node: infinite count (see cost_forest.cc)
  HugeVector<std::uint64_t> sum_;       // Fenwick tree (1-based) of the finite parts
  HugeVector<std::int32_t> inf_;        // Fenwick tree (1-based) of the infinite counts
  SlackTree slack_;
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_COST_FOREST_H_
