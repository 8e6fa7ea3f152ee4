// Run-time state, events, cost-based traversal and suggestions over a planning::Model.
//
// Semantics (ConcHRC paper, Section IV), with every id relative to one Model:
//  - A node is feasible iff its graph instance is active, it is not met, and either it is a leaf
//    that mirrors nothing (leaves are feasible from the start) or a solved hyper-arc leads into it.
//    Mirror leaves (entangled nodes, and lower leaves mapped from an upper arc's children) are
//    never feasible: their met state is always their source's, set the moment the source is met.
//  - A hyper-arc is feasible iff its graph is active, all its children are met, it is not solved,
//    it has not been made unfeasible by a sibling, and, when a lower graph refines it, that lower
//    graph is feasible (has a feasible node or hyper-arc). A lower graph is active iff the arc it
//    refines has all children met, is not solved and not made unfeasible, and the arc's graph is
//    active; top-level graphs are always active.
//  - A hyper-arc is solved when all its actions are done respecting the precedence (or when it is
//    reported solved directly: an override, accepted for any feasible arc). When an arc is solved
//    every OTHER arc that is feasible at that moment and shares a child with it is made unfeasible
//    for good (the paper's rule, applied exactly to the arcs feasible at that moment).
//  - A refined arc is solved iff its lower graph is solved (the lower root is met); its parent is
//    then met at once (M2: the lower root and the parent are the same state). Reporting a refined
//    arc solved meets the lower root and the parent. An unrefined arc's parent becomes feasible and
//    is met by a node event (or at once with EngineOptions::meet_parent_on_solve).
//  - A graph is solved iff its root is met; the whole model is solved iff the top graph's root is
//    met; it has failed iff no node and no hyper-arc is feasible anywhere and it is not solved.
//
// Cost (what remaining_cost() returns), for node n in the current state:
//    R(n) = 0                                      if n is met
//         = c(n)                                   if n is an unmet lower leaf mapped (M1)
//                                                  from an upper child, costs substituting
//         = R(source)                              same, costs additive
//         = 0, or +inf if R(source) is +inf         if n is an unmet entangled leaf: the work
//                                                  to meet its source belongs to the source
//                                                  graph's planner and is counted there, once
//         = c(n)                                   if n is an unmet leaf, or a solved arc leads in
//         = c(n) + min over arcs h into n that are not made unfeasible of V(h)   otherwise
//    V(h) = c(h) + sum of the remaining action costs of h + sum over children m of R(m)
//    refined h, Model::refined_arc_cost() == kSubstitute (text format; YAML default):
//    V(h) = R(root of the lower graph) + sum over children m of R(m)
//    refined h, kAdditive (YAML `refined_arc_cost: additive`):
//    V(h) = c(h) + R(root of the lower graph) + sum over unmapped children m of R(m)
//  Substitution is the original library's rule: a refined hyper-arc costs its lower graph's
//  minimum path cost (root, internal nodes, arcs and the lower graph's own leaves) in place of its
//  own cost, and the arc's children are counted in the upper graph. At the start of a run R(root)
//  then equals the original's minimum path cost; afterwards R follows the state (the original
//  freezes a lower graph's cost at load time). A lower leaf mapped from an upper child is met when
//  the child is, so its own cost stops counting then.
//  (+infinity when no arc remains; the root's R is the cheapest remaining cost of the model.)
//  The remaining cost of an action is the cheapest of its allowed agents' costs (from the cost
//  hook when one is set, else the file's per-agent or default cost); done actions cost nothing.
//  This is the minimum, over the DERIVATION TREES of the remaining graph, of the sum of the
//  costs of the tree's unmet nodes and unsolved arcs. A node needed by two arcs of one derivation
//  (AND-sharing, e.g. {A}->B and {A,B}->C) is counted once per use, so R over-estimates the cost
//  of such a cooperation path counted with distinct nodes and arcs; when no unmet node is needed
//  twice within a path (every path of tree- and chain-shaped graphs, such as the table assembly
//  and the inspection graphs, however many arcs share a node as alternatives) R equals the
//  distinct-element path cost exactly. We chose this because the distinct-element optimum is the
//  minimum-cost solution graph of an AND/OR DAG, which is NP-hard; SelectedPath() reports the
//  distinct-element cost of the path the engine follows. Unfeasibility that only arises later
//  (two arcs that will share a child when both become feasible) is not anticipated by R.
//  Costs are exact integers of 1e-6 (cost_units.h): a file's costs must be representable so (else
//  the load is refused, file:line), a cost hook's answers are rounded to 1e-6, and sums are exact
//  in any order. R is kept by default in a shift forest (cost_forest.h, EngineOptions::lazy_costs):
//  an event that shifts a whole chain of ancestors costs O(log n), not one recomputation per
//  ancestor, also where the ancestors have alternatives without the changed input (a refined
//  arc's parent with a flat alternative: the alternative is slack, "Slack" in cost_forest.h). With
//  lazy_costs off, only nodes whose inputs changed are recomputed, in topological order, and
//  propagation stops where R does not change. Either way the values are exactly CostsFromScratch(),
//  and the best arcs are the same (the first cheapest in in_arcs order). Every recomputation of all
//  costs (construction, SetActionCostFn, RefreshCosts) first checks a bound on |R| over all states;
//  beyond cost_units.h's range it throws CostRangeError.
#ifndef CONCHRC_PLANNING_ENGINE_H_
#define CONCHRC_PLANNING_ENGINE_H_

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "planning/cost_forest.h"
#include "planning/cost_units.h"
#include "planning/model.h"

namespace conchrc::planning {

inline constexpr double kInfinity = std::numeric_limits<double>::infinity();

// The logical state of a model: plain flag vectors indexed by id, cheap to copy.
struct State {
  HugeVector<std::uint8_t> met;             // per node
  HugeVector<std::uint8_t> node_feasible;   // per node
  HugeVector<std::uint8_t> has_solved_in;   // per node: a solved arc leads into it
  HugeVector<std::uint8_t> solved;          // per arc
  HugeVector<std::uint8_t> disabled;        // per arc: made unfeasible by a sibling
  HugeVector<std::uint8_t> arc_feasible;    // per arc
  HugeVector<std::int32_t> unmet_children;  // per arc
  HugeVector<std::uint8_t> done;            // per action
  HugeVector<std::uint8_t> active;          // per graph instance
  HugeVector<std::int32_t> feasible_count;  // per graph instance: feasible nodes + arcs
  std::int64_t total_feasible = 0;
};

enum class EventStatus {
  kAccepted,
  kUnknownName,    // no such node, arc, action or graph
  kAmbiguousName,  // an unqualified name that several graphs use: write graph/name
  kUnknownAgent,
  kNotFeasible,  // the node or arc exists but is not feasible now
  kMirrored,     // the node is entangled/mapped: it is met through its source
  kAlreadyDone,  // the node is met, the arc solved or the action done already
  kOutOfOrder,   // the action's predecessors are not all done
  kAgentNotAllowed,
  kMalformed,  // an event line that cannot be parsed
};
const char* ToString(EventStatus status);

struct EventResult {
  EventStatus status = EventStatus::kAccepted;
  std::string message;  // empty when accepted
  bool ok() const { return status == EventStatus::kAccepted; }
};

enum class GraphStatus {
  kSolved,    // root met
  kActive,    // something in it is feasible
  kWaiting,   // nothing feasible, but an entangled leaf still waits for its source
  kInactive,  // a lower graph whose arc is not enabled
  kFailed,    // nothing feasible and nothing to wait for
};
const char* ToString(GraphStatus status);

struct EngineOptions {
  // Meet the parent of an unrefined arc as soon as the arc is solved (the paper keeps it feasible
  // until reported met; refined arcs always meet it, M2).
  bool meet_parent_on_solve = false;
  // Keep R lazily in a shift forest (cost_forest.h): an event costs O(k log n) for the k nodes
  // whose cost changes other than by a shift of their whole alternative set, instead of one
  // recomputation per ancestor whose R changes. Off: eager propagation (one recomputation per
  // changed node; no forest to build at load). Both are exact (integer costs, cost_units.h).
  bool lazy_costs = true;
};

// Action cost per agent: return nullopt to use the model's cost. Used for allocation and for R.
using ActionCostFn = std::function<std::optional<double>(const Model&, ActionId, AgentId)>;

class Engine {
 public:
  explicit Engine(std::shared_ptr<const Model> model, EngineOptions options = {});

  const Model& model() const { return *model_; }
  const State& state() const { return state_; }

  // Events. Impossible events are rejected with a reason and leave the state untouched.
  EventResult MeetNode(NodeId node);
  EventResult MeetNode(std::string_view name);
  EventResult SolveArc(ArcId arc);
  EventResult SolveArc(std::string_view name);
  // agent may be kNone (unknown performer): any allowed agent is assumed.
  EventResult DoAction(ActionId action, AgentId agent);
  EventResult DoAction(std::string_view arc, std::string_view action, std::string_view agent = {});

  // Queries.
  bool met(NodeId n) const { return state_.met[Index(n)] != 0; }
  bool feasible(NodeId n) const { return state_.node_feasible[Index(n)] != 0; }
  bool solved(ArcId a) const { return state_.solved[Index(a)] != 0; }
  bool arc_feasible(ArcId a) const { return state_.arc_feasible[Index(a)] != 0; }
  bool disabled(ArcId a) const { return state_.disabled[Index(a)] != 0; }
  bool done(ActionId a) const { return state_.done[Index(a)] != 0; }
  bool active(GraphId g) const { return state_.active[Index(g)] != 0; }
  GraphStatus status(GraphId graph) const;
  bool solved() const { return met(model_->graph(model_->top()).root); }
  bool failed() const { return state_.total_feasible == 0 && !solved(); }
  std::int64_t feasible_count() const { return state_.total_feasible; }

  // Remaining cost R(n) (see the header comment).
  double remaining_cost(NodeId n) const { return CostOf(remaining_units(n)); }
  // The same in exact units of 1e-6 (cost_units.h; kInfiniteUnits for +infinity).
  CostUnits remaining_units(NodeId n) const {
    return forest_ ? lazy_.Get(*forest_, n) : cost_[Index(n)];
  }
  // The model's remaining cost: the sum of R(root) over the top-level graph instances (the
  // concurrent graphs and the termination layer), each graph's own work counted once.
  double remaining_cost() const;
  CostUnits remaining_units() const;
  // The arc the cheapest derivation uses into n (kNone if met, fed by a solved arc, or a leaf).
  // (kNone when R(n) is +infinity: no arc leads anywhere; with lazy costs a node whose R became
  // infinite by a shift keeps a stale best_ entry, never read.)
  ArcId best_arc(NodeId n) const {
    return remaining_units(n) == kInfiniteUnits ? kNone : best_[Index(n)];
  }
  double ActionCost(ActionId action, AgentId agent) const;
  // c(h) + remaining action costs (not children); 0 for a refined arc when costs substitute.
  double RemainingArcCost(ArcId arc) const;
  CostUnits RemainingArcUnits(ArcId arc) const;

  // (What the cheapest path suggests next, and the path itself: planning/traversal.h.)

  // Cost hook: replaces the model's action costs (rounded to 1e-6, cost_units.h); recomputes
  // every cost (CostRangeError, and the previous hook kept, when they leave the range). Call
  // RefreshCosts() when the hook's answers change (e.g. new simulator predictions).
  void SetActionCostFn(ActionCostFn fn);
  void RefreshCosts();
  // Costs recomputed from scratch for the current state (tests compare them to the incremental).
  std::vector<double> CostsFromScratch() const;

  // Bytes held by the state, the costs and (lazy costs) the shift forest: for benchmarks.
  std::size_t MemoryBytes() const;

 private:
  template <typename Id>
  static std::size_t Index(Id id) {
    return static_cast<std::size_t>(id);
  }
  bool Cond1(ArcId a) const;
  bool ComputeNodeFeasible(NodeId n) const;
  bool ComputeArcFeasible(ArcId a) const;
  void SetNodeFeasible(NodeId n, bool value);
  void AdjustCount(GraphId g, int delta);
  void RefreshNode(NodeId n);
  void RefreshArc(ArcId a);
  void RefreshGraph(GraphId g);
  void ApplyMeet(NodeId n);
  void ApplySolve(ArcId a, std::vector<NodeId>* to_meet);
  void Drain(std::vector<NodeId>* to_meet);
  std::string WhyNodeNotFeasible(NodeId n) const;
  std::string WhyArcNotFeasible(ArcId a) const;
  template <typename Cost>
  CostUnits ArcValue(ArcId a, const Cost& cost) const;
  template <typename Cost>
  CostUnits ComputeCost(NodeId n, const Cost& cost, ArcId* best) const;
  // ComputeCost for a partially attached node (cost_forest.h, "Slack"), with its slack keys.
  struct SlackKeys {
    std::int64_t below = SlackTree::kNoSlack, above = SlackTree::kNoSlack;
  };
  template <typename Cost>
  CostUnits ComputeSlackCost(NodeId n, const Cost& cost, ArcId* best, SlackKeys* keys) const;
  // Marks the topmost partially attached nodes strictly inside x's subtree whose keys are
  // negative (every topmost one with `all`).
  void MarkSlackBelow(NodeId x, bool all);
  void CheckCostRange(ScratchArena* scratch) const;  // (its temporary bounds in *scratch)
  void MarkCostDirty(NodeId n);
  void PropagateCosts();
  void PropagateLazyCosts();

  std::shared_ptr<const Model> model_;
  EngineOptions options_;
  State state_;
  std::vector<CostUnits> cost_;  // eager costs (empty when forest_ is set: see lazy_)
  HugeVector<ArcId> best_;
  std::shared_ptr<const CostForest> forest_;  // set with EngineOptions::lazy_costs
  LazyCosts lazy_;
  ActionCostFn cost_fn_;
  // Scratch for incremental propagation: a binary min-heap of topological ranks.
  std::vector<int> heap_;
  HugeVector<std::uint8_t> queued_;
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_ENGINE_H_
