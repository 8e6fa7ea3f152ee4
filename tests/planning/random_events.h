// Random feasible events for the planning property tests (property_test.cc,
// lazy_cost_property_test.cc): what can happen next in an engine, and making it happen.
#ifndef CONCHRC_TESTS_PLANNING_RANDOM_EVENTS_H_
#define CONCHRC_TESTS_PLANNING_RANDOM_EVENTS_H_

#include <cstdint>
#include <vector>

#include "planning/engine.h"

namespace conchrc::planning {

// One event possible now.
struct Candidate {
  enum class Kind { kMeet, kSolve, kAction };
  Kind kind;
  std::int32_t id;  // the node (kMeet), hyper-arc (kSolve) or action (kAction)
};

// All events possible now: feasible non-mirror nodes, feasible arcs, ready actions (an action
// not done whose predecessors in its arc are all done).
std::vector<Candidate> Candidates(const Engine& e);

// Applies `c` to `e`; an action is done by its first agent (none when it names no agent).
EventResult Apply(Engine& e, const Candidate& c);

}  // namespace conchrc::planning

#endif  // CONCHRC_TESTS_PLANNING_RANDOM_EVENTS_H_
