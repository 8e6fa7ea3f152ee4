#include "tests/planning/random_events.h"

#include <cstdlib>

namespace conchrc::planning {

std::vector<Candidate> Candidates(const Engine& e) {
  const Model& m = e.model();
  std::vector<Candidate> out;
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n) {
    if (e.feasible(n)) out.push_back({Candidate::Kind::kMeet, n});
  }
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs().size()); ++a) {
    if (!e.arc_feasible(a)) continue;
    out.push_back({Candidate::Kind::kSolve, a});
    const Arc& arc = m.arc(a);
    for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i) {
      bool ready = !e.done(i);
      for (int p : m.action(i).predecessors) ready = ready && e.done(arc.first_action + p);
      if (ready) out.push_back({Candidate::Kind::kAction, i});
    }
  }
  return out;
}

EventResult Apply(Engine& e, const Candidate& c) {
  switch (c.kind) {
    case Candidate::Kind::kMeet:
      return e.MeetNode(c.id);
    case Candidate::Kind::kSolve:
      return e.SolveArc(c.id);
    case Candidate::Kind::kAction: {
      const Action& action = e.model().action(c.id);
      return e.DoAction(c.id, action.agents.empty() ? kNone : action.agents.front());
    }
  }
  std::abort();  // not reached: every kind is handled above
}

}  // namespace conchrc::planning
