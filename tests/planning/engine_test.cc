// The paper's definitions (Section IV), one test each, on small graphs.
#include "planning/engine.h"

#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "planning/traversal.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

std::shared_ptr<const Model> Yaml(const std::string& body, int objects = 0) {
  return std::make_shared<const Model>(
      BuildModel(ParseYamlSpec("conchrc_graph: 1\nname: t\n" + body, "t.yaml"), objects));
}

// a -> b (h1, cost 1) and a -> b (h2, cost 3); {b, c} -> r (h3).
const char* kOr = R"(
graphs:
  - name: g
    nodes: [a, b, c, r]
    arcs:
      - {name: h1, children: [a], parent: b, cost: 1}
      - {name: h2, children: [a], parent: b, cost: 3}
      - {name: h3, children: [b, c], parent: r, cost: 2}
)";

TEST(Definitions, LeavesAreFeasibleAtTheStartAndANodeIsFeasibleIffASolvedArcLeadsInAndItIsNotMet) {
  Engine e(Yaml(kOr));
  const Model& m = e.model();
  EXPECT_TRUE(e.feasible(m.FindNode("a")));
  EXPECT_TRUE(e.feasible(m.FindNode("c")));
  EXPECT_FALSE(e.feasible(m.FindNode("b")));
  EXPECT_EQ(e.MeetNode("b").status, EventStatus::kNotFeasible);
  ASSERT_TRUE(e.MeetNode("a").ok());
  EXPECT_FALSE(e.feasible(m.FindNode("a")));  // met
  ASSERT_TRUE(e.SolveArc("h1").ok());
  EXPECT_TRUE(e.feasible(m.FindNode("b")));  // a solved arc leads into it
  ASSERT_TRUE(e.MeetNode("b").ok());
  EXPECT_FALSE(e.feasible(m.FindNode("b")));
}

TEST(Definitions, AnArcIsFeasibleIffAllChildrenAreMetAndItIsNotSolved) {
  Engine e(Yaml(kOr));
  const Model& m = e.model();
  const ArcId h3 = m.FindArc("h3");
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.SolveArc("h1").ok());
  ASSERT_TRUE(e.MeetNode("b").ok());
  EXPECT_FALSE(e.arc_feasible(h3));  // c not met
  EXPECT_EQ(e.SolveArc("h3").status, EventStatus::kNotFeasible);
  ASSERT_TRUE(e.MeetNode("c").ok());
  EXPECT_TRUE(e.arc_feasible(h3));
  ASSERT_TRUE(e.SolveArc(h3).ok());
  EXPECT_FALSE(e.arc_feasible(h3));  // solved
  EXPECT_EQ(e.SolveArc(h3).status, EventStatus::kAlreadyDone);
}

TEST(Definitions, AnArcIsSolvedIffAllItsActionsAreDoneInTheExpectedOrder) {
  Engine e(Yaml(R"(
agents: [{name: r1}, {name: r2}]
graphs:
  - name: g
    nodes: [a, b]
    arcs:
      - name: h
        children: [a]
        parent: b
        actions:
          - {name: x, agents: [r1]}
          - {name: y, agents: [r2], after: []}
          - {name: z, agents: [r1, r2], after: [x, y]}
)"));
  ASSERT_TRUE(e.MeetNode("a").ok());
  EXPECT_EQ(e.DoAction("h", "z", "r1").status, EventStatus::kOutOfOrder);
  EXPECT_EQ(e.DoAction("h", "x", "r2").status, EventStatus::kAgentNotAllowed);
  EXPECT_EQ(e.DoAction("h", "x", "nobody").status, EventStatus::kUnknownAgent);
  ASSERT_TRUE(e.DoAction("h", "y", "r2").ok());  // y does not wait for x
  EXPECT_EQ(e.DoAction("h", "z", "r1").status, EventStatus::kOutOfOrder);
  ASSERT_TRUE(e.DoAction("h", "x", "r1").ok());
  EXPECT_FALSE(e.solved(e.model().FindArc("h")));
  EXPECT_EQ(e.DoAction("h", "x", "r1").status, EventStatus::kAlreadyDone);
  ASSERT_TRUE(e.DoAction("h", "z", "r2").ok());
  EXPECT_TRUE(e.solved(e.model().FindArc("h")));
  EXPECT_TRUE(e.feasible(e.model().FindNode("b")));
}

TEST(Definitions, SolvingAnArcMakesEveryOtherFeasibleArcSharingAChildUnfeasible) {
  Engine e(Yaml(R"(
graphs:
  - name: g
    nodes: [a, c, b1, b2, b3, r]
    arcs:
      - {name: h1, children: [a], parent: b1}
      - {name: h2, children: [a], parent: b2}
      - {name: h3, children: [a, c], parent: b3}
      - {name: hr1, children: [b1], parent: r}
      - {name: hr2, children: [b2], parent: r}
      - {name: hr3, children: [b3], parent: r}
)"));
  const Model& m = e.model();
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.SolveArc("h1").ok());
  EXPECT_TRUE(e.disabled(m.FindArc("h2")));  // was feasible, shares a
  EXPECT_FALSE(e.arc_feasible(m.FindArc("h2")));
  EXPECT_FALSE(e.disabled(m.FindArc("h3")));  // was not feasible (c unmet): the rule spares it
  EXPECT_EQ(e.SolveArc("h2").status, EventStatus::kNotFeasible);
  ASSERT_TRUE(e.MeetNode("c").ok());
  EXPECT_TRUE(e.arc_feasible(m.FindArc("h3")));
}

TEST(Definitions, TheGraphIsSolvedIffItsRootIsMet) {
  Engine e(Yaml(kOr));
  for (const char* n : {"a", "c"}) ASSERT_TRUE(e.MeetNode(n).ok());
  ASSERT_TRUE(e.SolveArc("h2").ok());
  ASSERT_TRUE(e.MeetNode("b").ok());
  ASSERT_TRUE(e.SolveArc("h3").ok());
  EXPECT_FALSE(e.solved());  // the arc is solved but the root is only feasible
  EXPECT_EQ(e.status(0), GraphStatus::kActive);
  ASSERT_TRUE(e.MeetNode("r").ok());
  EXPECT_TRUE(e.solved());
  EXPECT_EQ(e.status(0), GraphStatus::kSolved);
}

TEST(Definitions, TheProcessFailsIffNoNodeAndNoArcIsFeasible) {
  // {a} -> b (h1) and {a} -> c (h2), {b, c} -> r: solving h1 makes h2 unfeasible, c can never be
  // met, and once b is met nothing is feasible any more.
  Engine e(Yaml(R"(
graphs:
  - name: g
    nodes: [a, b, c, r]
    arcs:
      - {name: h1, children: [a], parent: b}
      - {name: h2, children: [a], parent: c}
      - {name: h3, children: [b, c], parent: r}
)"));
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.SolveArc("h1").ok());
  EXPECT_FALSE(e.failed());
  EXPECT_EQ(e.remaining_cost(), kInfinity);  // no cooperation path remains already
  ASSERT_TRUE(e.MeetNode("b").ok());
  EXPECT_TRUE(e.failed());
  EXPECT_EQ(e.status(0), GraphStatus::kFailed);
  EXPECT_TRUE(Suggest(e).empty());
}

TEST(Definitions, NodesCarryProcesses) {
  const auto m = Yaml(
      "graphs:\n  - name: g\n    nodes: [{name: a, processes: [track, log]}, b]\n"
      "    arcs: [{name: h, children: [a], parent: b}]\n");
  EXPECT_EQ(m->node(m->FindNode("a")).processes, (std::vector<std::string>{"track", "log"}));
}

const char* kTwoLayer = R"(
graphs:
  - name: top
    nodes: [s, t, u]
    arcs:
      - {name: refined, children: [s], parent: t, cost: 1, lower: low}
      - {name: flat, children: [s], parent: t, cost: 10}
      - {name: last, children: [t], parent: u}
  - name: low
    nodes: [in, mid, out]
    arcs:
      - {name: l1, children: [in], parent: mid, cost: 1}
      - {name: l2, children: [mid], parent: out, cost: 1}
)";

TEST(Definitions, NLayerArcIsFeasibleIffItsLowerGraphIsFeasible) {
  Engine e(Yaml(kTwoLayer));
  const Model& m = e.model();
  const ArcId refined = m.FindArc("refined");
  const GraphId low = m.arc(refined).lower;
  EXPECT_EQ(e.status(low), GraphStatus::kInactive);
  EXPECT_FALSE(e.arc_feasible(refined));
  EXPECT_EQ(e.SolveArc("l1").status, EventStatus::kNotFeasible);  // lower graph not active
  ASSERT_TRUE(e.MeetNode("s").ok());
  EXPECT_TRUE(e.met(m.FindNode("low/in")));  // M1: child -> leaf, at once
  EXPECT_TRUE(e.arc_feasible(m.FindArc("l1")));
  EXPECT_TRUE(e.arc_feasible(refined));
  ASSERT_TRUE(e.SolveArc("l1").ok());
  EXPECT_TRUE(e.arc_feasible(refined));  // mid is feasible
  ASSERT_TRUE(e.MeetNode("mid").ok());
  EXPECT_TRUE(e.arc_feasible(refined));  // l2 is feasible
  // cost (substitution): the remaining lower graph (l2 1) in place of refined's own 1, < flat 10
  EXPECT_EQ(e.best_arc(m.FindNode("t")), refined);
  EXPECT_EQ(e.remaining_cost(m.FindNode("t")), 1.0);
  // the additive reading: refined 1 + remaining lower (l2 1) = 2
  Engine additive(Yaml(std::string("refined_arc_cost: additive\n") + kTwoLayer));
  ASSERT_TRUE(additive.MeetNode("s").ok());
  ASSERT_TRUE(additive.SolveArc("l1").ok());
  ASSERT_TRUE(additive.MeetNode("mid").ok());
  EXPECT_EQ(additive.remaining_cost(additive.model().FindNode("t")), 2.0);
}

TEST(Definitions, NLayerArcIsSolvedIffItsLowerGraphIsSolved) {
  Engine e(Yaml(kTwoLayer));
  const Model& m = e.model();
  const ArcId refined = m.FindArc("refined");
  for (const char* step : {"s"}) ASSERT_TRUE(e.MeetNode(step).ok());
  ASSERT_TRUE(e.SolveArc("l1").ok());
  ASSERT_TRUE(e.MeetNode("mid").ok());
  ASSERT_TRUE(e.SolveArc("l2").ok());
  EXPECT_FALSE(e.solved(refined));  // lower root feasible, not met
  ASSERT_TRUE(e.MeetNode("out").ok());
  EXPECT_TRUE(e.solved(refined));
  EXPECT_TRUE(e.met(m.FindNode("t")));  // M2: parent <-> lower root
  EXPECT_TRUE(e.disabled(m.FindArc("flat")));
  EXPECT_EQ(e.status(m.arc(refined).lower), GraphStatus::kSolved);
}

TEST(Definitions, NLayerOverrideOfARefinedArcSolvesItsLowerGraph) {
  Engine e(Yaml(kTwoLayer));
  ASSERT_TRUE(e.MeetNode("s").ok());
  ASSERT_TRUE(e.SolveArc("refined").ok());
  EXPECT_TRUE(e.met(e.model().FindNode("low/out")));
  EXPECT_TRUE(e.met(e.model().FindNode("t")));
}

TEST(Definitions, NLayerAnyDepth) {
  std::string body = "graphs:\n";
  const int depth = 6;
  for (int k = 0; k < depth; ++k) {
    const std::string index = std::to_string(k), next = std::to_string(k + 1);
    body.append("  - name: L").append(index).append("\n    nodes: [a, b]\n    arcs: [{name: h");
    body.append(index).append(", children: [a], parent: b, cost: 1");
    if (k + 1 < depth) body.append(", lower: L").append(next);
    body.append("}]\n");
  }
  Engine e(Yaml(body));
  const Model& m = e.model();
  EXPECT_EQ(m.graph(m.FindGraph("L5")).depth, 5);
  // substitution: each refined arc counts its lower graph in place of itself, down to L5's h5
  EXPECT_EQ(e.remaining_cost(), 1.0);
  EXPECT_EQ(Engine(Yaml("refined_arc_cost: additive\n" + body)).remaining_cost(), 6.0);
  ASSERT_TRUE(e.MeetNode("L0/a").ok());
  for (const char* layer : {"L0", "L1", "L2", "L3", "L4", "L5"})
    EXPECT_TRUE(e.active(m.FindGraph(layer))) << layer;
  EXPECT_TRUE(e.arc_feasible(m.FindArc("h0")));  // feasible because the deepest graph is
  const std::vector<Step> steps = Suggest(e, m.top());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].kind, StepKind::kSolveArc);
  EXPECT_EQ(steps[0].arc, m.FindArc("h5"));
  ASSERT_TRUE(e.SolveArc("h5").ok());
  EXPECT_FALSE(e.solved());              // L5/b only feasible
  ASSERT_TRUE(e.MeetNode("L5/b").ok());  // solves h4 ... h0 and meets every b at once
  EXPECT_TRUE(e.solved());
}

const char* kConcurrent = R"(
graphs:
  - name: g1
    nodes: [a, b]
    arcs: [{name: h, children: [a], parent: b, cost: 2}]
  - name: g2
    nodes: [{name: e, entangled: g1/b}, f, g]
    arcs:
      - {name: k, children: [e], parent: f, cost: 3}
      - {name: m, children: [f], parent: g, cost: 1}
)";

TEST(Definitions, CLayerEntangledLeafMirrorsItsSourceAtOnce) {
  Engine e(Yaml(kConcurrent));
  const Model& m = e.model();
  const NodeId entangled = m.FindNode("g2/e");
  EXPECT_EQ(e.status(m.FindGraph("g2")), GraphStatus::kWaiting);
  EXPECT_EQ(e.status(m.FindGraph("g1")), GraphStatus::kActive);
  EXPECT_FALSE(e.feasible(entangled));
  EXPECT_EQ(e.MeetNode(entangled).status, EventStatus::kMirrored);
  // each graph's own work: g1 2, g2 4, synthesised termination 0
  EXPECT_EQ(e.remaining_cost(), 6.0);
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.SolveArc("h").ok());
  EXPECT_FALSE(e.met(entangled));
  ASSERT_TRUE(e.MeetNode("b").ok());
  EXPECT_TRUE(e.met(entangled));  // the same event
  EXPECT_TRUE(e.arc_feasible(m.FindArc("k")));
  EXPECT_EQ(e.status(m.FindGraph("g1")), GraphStatus::kSolved);
  EXPECT_EQ(e.status(m.FindGraph("g2")), GraphStatus::kActive);
  EXPECT_FALSE(e.solved());  // the termination layer waits for g2 too
  ASSERT_TRUE(e.SolveArc("k").ok());
  ASSERT_TRUE(e.MeetNode("f").ok());
  ASSERT_TRUE(e.SolveArc("m").ok());
  ASSERT_TRUE(e.MeetNode("g").ok());
  EXPECT_TRUE(e.met(m.graph(m.top()).root) == false);  // termination arc is feasible
  ASSERT_TRUE(e.SolveArc("all done").ok());
  ASSERT_TRUE(e.MeetNode("terminated").ok());
  EXPECT_TRUE(e.solved());
}

TEST(Definitions, CLayerGraphsProgressConcurrently) {
  Engine e(Yaml(R"(
graphs:
  - {name: g1, nodes: [a, b], arcs: [{name: h1, children: [a], parent: b}]}
  - {name: g2, nodes: [c, d], arcs: [{name: h2, children: [c], parent: d}]}
)"));
  const std::vector<Step> steps = Suggest(e);
  ASSERT_EQ(steps.size(), 2u);  // one step for each graph at the same time
  EXPECT_EQ(steps[0].graph, e.model().FindGraph("g1"));
  EXPECT_EQ(steps[1].graph, e.model().FindGraph("g2"));
  ASSERT_TRUE(e.MeetNode("c").ok());
  ASSERT_TRUE(e.SolveArc("h2").ok());  // g2 moves while g1 has not started
  EXPECT_TRUE(e.feasible(e.model().FindNode("a")));
}

TEST(Events, RejectionsLeaveTheStateUntouched) {
  Engine e(Yaml(kConcurrent));
  ASSERT_TRUE(e.MeetNode("a").ok());
  const State before = e.state();
  const std::vector<double> costs = e.CostsFromScratch();
  const EventResult results[] = {e.MeetNode("zzz"),
                                 e.SolveArc("zzz"),
                                 e.DoAction("h", "zzz"),
                                 e.MeetNode("a"),
                                 e.MeetNode("b"),
                                 e.MeetNode("e"),
                                 e.SolveArc("k"),
                                 e.SolveArc(12345),
                                 e.MeetNode(-1),
                                 e.DoAction(99, kNone),
                                 e.DoAction("zzz", "x", "y")};
  for (const EventResult& result : results) {
    EXPECT_FALSE(result.ok());
    EXPECT_FALSE(result.message.empty());
  }
  EXPECT_EQ(e.state().met, before.met);
  EXPECT_EQ(e.state().solved, before.solved);
  EXPECT_EQ(e.state().arc_feasible, before.arc_feasible);
  EXPECT_EQ(e.state().node_feasible, before.node_feasible);
  EXPECT_EQ(e.state().total_feasible, before.total_feasible);
  EXPECT_EQ(e.CostsFromScratch(), costs);
}

TEST(Traversal, OverrideOffThePathMovesTheEngineOntoTheNewPath) {
  Engine e(Yaml(kOr));
  const Model& m = e.model();
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.MeetNode("c").ok());
  EXPECT_EQ(e.best_arc(m.FindNode("b")), m.FindArc("h1"));  // cheaper: 1 against 3
  std::vector<Step> steps = Suggest(e, m.top());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].arc, m.FindArc("h1"));
  EXPECT_EQ(e.remaining_cost(), 3.0);
  ASSERT_TRUE(e.SolveArc("h2").ok());  // the operator does the other thing
  EXPECT_TRUE(e.disabled(m.FindArc("h1")));
  EXPECT_EQ(e.remaining_cost(), 2.0);
  steps = Suggest(e, m.top());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].kind, StepKind::kMeetNode);
  EXPECT_EQ(steps[0].node, m.FindNode("b"));
  ASSERT_TRUE(e.MeetNode("b").ok());
  steps = Suggest(e, m.top());
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].arc, m.FindArc("h3"));
}

TEST(Traversal, WhatIfCopiesAreIndependent) {
  Engine e(Yaml(kOr));
  ASSERT_TRUE(e.MeetNode("a").ok());
  Engine what_if = e;
  ASSERT_TRUE(what_if.SolveArc("h2").ok());
  EXPECT_FALSE(e.solved(e.model().FindArc("h2")));
  EXPECT_TRUE(e.arc_feasible(e.model().FindArc("h1")));
  EXPECT_EQ(e.remaining_cost(), 3.0);
  EXPECT_EQ(what_if.remaining_cost(), 2.0);
}

TEST(Traversal, MeetParentOnSolveOption) {
  Engine e(Yaml(kOr), EngineOptions{true});
  ASSERT_TRUE(e.MeetNode("a").ok());
  ASSERT_TRUE(e.SolveArc("h1").ok());
  EXPECT_TRUE(e.met(e.model().FindNode("b")));
}

}  // namespace
}  // namespace conchrc::planning
