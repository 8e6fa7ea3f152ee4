// Reading the path an Engine follows: the next feasible steps along the cheapest derivation
// (the suggestions a planner allocates from) and the solution graph itself with its
// distinct-element cost. Read-only over Engine's public state; the semantics of feasibility and of
// R(n) are in planning/engine.h.
#ifndef CONCHRC_PLANNING_TRAVERSAL_H_
#define CONCHRC_PLANNING_TRAVERSAL_H_

#include <cstddef>
#include <string>
#include <vector>

#include "planning/engine.h"
#include "planning/model.h"

namespace conchrc::planning {

enum class StepKind {
  kMeetNode,  // report `node` met (a feasible node)
  kSolveArc,  // perform and report `arc` (a feasible arc without actions)
  kDoAction,  // an agent performs `action` of the feasible arc `arc`
  kWait,      // `node` mirrors `waits_for` in another graph, which is not met yet
};
const char* ToString(StepKind kind);

struct AgentOption {
  AgentId agent = kNone;
  double cost = 0.0;
};

struct Step {
  StepKind kind = StepKind::kMeetNode;
  GraphId graph = kNone;
  NodeId node = kNone;
  ArcId arc = kNone;
  ActionId action = kNone;
  NodeId waits_for = kNone;
  std::vector<AgentOption> agents;  // allowed agents, cheapest first: agents[0] is the allocation
};

struct PathSummary {
  std::vector<NodeId> nodes;  // unmet nodes of the followed solution graph (distinct)
  std::vector<ArcId> arcs;    // unsolved arcs of it (distinct)
  double cost = 0.0;          // sum of their remaining costs, each counted once; inf if none
};

inline constexpr std::size_t kAllSteps = static_cast<std::size_t>(-1);

// Next feasible steps along the cheapest path of one graph instance (from its root). Walks only
// the cheapest path's frontier. At most `limit` steps are returned (the walk stops there), in the
// order of a depth-first walk of the cheapest derivation (children in declaration order).
std::vector<Step> Suggest(const Engine& engine, GraphId graph, std::size_t limit = kAllSteps);
// The same over every top-level graph and then the termination layer (its waits left out).
std::vector<Step> SuggestUpTo(const Engine& engine, std::size_t limit);
inline std::vector<Step> Suggest(const Engine& engine) { return SuggestUpTo(engine, kAllSteps); }

// The solution graph the engine follows from `graph`'s root, with its distinct-element cost.
PathSummary SelectedPath(const Engine& engine, GraphId graph);

// One line for people: `do "graph/arc" "action" by agent (cost c), or other (c2)`.
std::string Describe(const Model& model, const Step& step);

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_TRAVERSAL_H_
