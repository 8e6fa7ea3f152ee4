// Suggestions along the cheapest derivation, the selected path's distinct-element cost, and the
// lines people read (planning/traversal.h).
#include "planning/traversal.h"

#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "planning/engine.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

std::shared_ptr<const Model> Yaml(const std::string& body) {
  return std::make_shared<const Model>(
      BuildModel(ParseYamlSpec("conchrc_graph: 1\nname: t\n" + body, "t.yaml"), 0));
}

TEST(Suggest, AllocatesByCapabilityAndCostAndFollowsTheCostHook) {
  Engine e(Yaml(R"(
agents:
  - {name: human, human: true, capabilities: [carry]}
  - {name: robot, capabilities: [carry]}
  - {name: camera, capabilities: [look]}
graphs:
  - name: g
    nodes: [a, b]
    arcs:
      - name: h
        children: [a]
        parent: b
        actions: [{name: move, capability: carry, cost: 4, costs: {robot: 2}}]
)"));
  ASSERT_TRUE(e.MeetNode("a").ok());
  std::vector<Step> steps = Suggest(e);
  ASSERT_EQ(steps.size(), 1u);
  ASSERT_EQ(steps[0].agents.size(), 2u);  // the camera cannot carry
  EXPECT_EQ(e.model().agent(steps[0].agents[0].agent).name, "robot");
  EXPECT_EQ(e.remaining_cost(), 2.0);
  // A simulator predicts the robot is slow today.
  e.SetActionCostFn([](const Model& m, ActionId, AgentId agent) -> std::optional<double> {
    if (agent != kNone && m.agent(agent).name == "robot") return 9.0;
    return std::nullopt;
  });
  steps = Suggest(e);
  EXPECT_EQ(e.model().agent(steps[0].agents[0].agent).name, "human");
  EXPECT_EQ(steps[0].agents[0].cost, 4.0);
  EXPECT_EQ(e.remaining_cost(), 4.0);
  EXPECT_EQ(e.CostsFromScratch()[static_cast<std::size_t>(e.model().FindNode("b"))], 4.0);
}

TEST(Suggest, StopsAtTheLimitAndLeavesTheTerminationLayersWaitsOut) {
  Engine e(Yaml(R"(
graphs:
  - {name: g1, nodes: [a, b, c], arcs: [{name: h, children: [a, b], parent: c}]}
  - name: g2
    nodes: [{name: e, entangled: g1/c}, f]
    arcs: [{name: k, children: [e], parent: f}]
)"));
  // Both leaves of g1 are feasible; g2 waits for g1/c through its entangled leaf.
  const std::vector<Step> all = Suggest(e);
  ASSERT_EQ(all.size(), 3u);
  EXPECT_EQ(all[0].kind, StepKind::kMeetNode);
  EXPECT_EQ(all[1].kind, StepKind::kMeetNode);
  EXPECT_EQ(all[2].kind, StepKind::kWait);
  EXPECT_EQ(all[2].waits_for, e.model().FindNode("g1/c"));
  const std::vector<Step> one = SuggestUpTo(e, 1);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].node, all[0].node);
  // The synthesised termination layer's leaves mirror g1 and g2; their waits are not suggested.
  for (const Step& step : all) EXPECT_NE(step.graph, e.model().top());
}

TEST(SelectedPath, CountsASharedNodeOnceAndIsInfiniteWhenNoArcIsLeft) {
  // {a} -> b (1) and {a, b} -> r (2): a is needed twice on the only path; its cost counts once.
  Engine e(Yaml(R"(
graphs:
  - name: g
    nodes: [{name: a, cost: 5}, b, r]
    arcs:
      - {name: h1, children: [a], parent: b, cost: 1}
      - {name: h2, children: [a, b], parent: r, cost: 2}
)"));
  const Model& m = e.model();
  const PathSummary path = SelectedPath(e, m.top());
  EXPECT_EQ(path.nodes.size(), 3u);
  EXPECT_EQ(path.arcs.size(), 2u);
  EXPECT_EQ(path.cost, 8.0);           // r 0 + h2 2 + a 5 + b 0 + h1 1
  EXPECT_GT(e.remaining_cost(), 8.0);  // R counts a once per use (engine.h)
  ASSERT_TRUE(e.MeetNode("a").ok());
  EXPECT_EQ(SelectedPath(e, m.top()).cost, 3.0);
}

TEST(Describe, NamesTheStepItsArcItsActionAndTheAgentsWithTheirCosts) {
  Engine e(Yaml(R"(
agents:
  - {name: human, human: true, capabilities: [carry]}
  - {name: robot, capabilities: [carry]}
graphs:
  - name: g
    nodes: [a, b]
    arcs:
      - name: h
        children: [a]
        parent: b
        actions: [{name: move, capability: carry, cost: 4, costs: {robot: 2}}]
)"));
  std::vector<Step> steps = Suggest(e);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(Describe(e.model(), steps[0]), "meet \"g/a\"");
  ASSERT_TRUE(e.MeetNode("a").ok());
  steps = Suggest(e);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(Describe(e.model(), steps[0]), "do \"g/h\" \"move\" by robot (cost 2), or human (4)");
}

}  // namespace
}  // namespace conchrc::planning
