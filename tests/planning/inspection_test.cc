// The paper's inspection c-layer graph (models/graphs/inspection.yaml) under scripted runs.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "planning/engine.h"
#include "planning/traversal.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

const std::string kModels = std::string(CONCHRC_MODELS_DIR) + "/graphs/";

// Performs every action of a feasible arc in order, each by its cheapest suggested agent.
void Perform(Engine& e, const std::string& arc_name) {
  const ArcId a = e.model().FindArc(arc_name);
  ASSERT_NE(a, kNone) << arc_name;
  ASSERT_TRUE(e.arc_feasible(a)) << arc_name;
  const Arc& arc = e.model().arc(a);
  if (arc.action_count == 0) {
    ASSERT_TRUE(e.SolveArc(a).ok()) << arc_name;
    return;
  }
  for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i) {
    const AgentId agent = e.model().action(i).agents.front();
    const EventResult result = e.DoAction(i, agent);
    ASSERT_TRUE(result.ok()) << arc_name << ": " << result.message;
  }
  ASSERT_TRUE(e.solved(a)) << arc_name;
}

void RunYoubot(Engine& e, int k) {
  const std::string g = "youbot#" + std::to_string(k) + "/";
  ASSERT_TRUE(e.MeetNode(g + "obj in ws").ok());
  for (const char* arc : {"approach object", "pick object", "bring to operator", "announce pick up",
                          "hand over", "put on table"})
    Perform(e, g + arc);
}

void RunBaxter(Engine& e, int k, const std::string& label) {
  const std::string g = "baxter#" + std::to_string(k) + "/";
  Perform(e, g + "grasp");
  Perform(e, g + "check");
  Perform(e, g + "classified " + label);  // the perception result
  if (label == "faulty") {
    Perform(e, g + "faulty to box");
    Perform(e, g + "sorted faulty");
  } else if (label == "non faulty") {
    Perform(e, g + "hand-over");
    Perform(e, g + "left arm box");
    Perform(e, g + "sorted non faulty");
  } else {
    Perform(e, g + "back to operator");
    Perform(e, g + "operator check");
    Perform(e, g + "sorted by operator");
  }
  ASSERT_EQ(e.status(e.model().FindGraph("baxter#" + std::to_string(k))), GraphStatus::kSolved);
}

TEST(Inspection, ConcurrentGraphsSolveUnderAScriptedRunIncludingTheNaBranch) {
  auto model = std::make_shared<const Model>(LoadModel(kModels + "inspection.yaml", 3));
  Engine e(model, EngineOptions{true});
  const Model& m = *model;
  ASSERT_EQ(m.agents().size(), 5u);
  for (const char* agent : {"operator", "baxter_left", "baxter_right", "youbot_base", "youbot_arm"})
    EXPECT_NE(m.FindAgent(agent), kNone) << agent;
  const NodeId new_object = m.FindNode("baxter#1/new object");
  EXPECT_EQ(m.node(new_object).mirror_of, m.FindNode("youbot#1/obj on table"));
  EXPECT_EQ(e.status(m.FindGraph("baxter#1")), GraphStatus::kWaiting);

  RunYoubot(e, 1);
  EXPECT_TRUE(e.met(new_object));  // entangled with G1's root: at once
  EXPECT_EQ(e.status(m.FindGraph("baxter#1")), GraphStatus::kActive);
  // Concurrency: the youBot's next object and Baxter's first one are suggested together.
  bool youbot_step = false, baxter_step = false;
  for (const Step& step : Suggest(e)) {
    youbot_step = youbot_step || step.graph == m.FindGraph("youbot#2");
    baxter_step = baxter_step || step.graph == m.FindGraph("baxter#1");
  }
  EXPECT_TRUE(youbot_step);
  EXPECT_TRUE(baxter_step);
  // Interleave: Baxter grasps object 1 while the youBot fetches object 2.
  ASSERT_TRUE(e.MeetNode("youbot#2/obj in ws").ok());
  Perform(e, "baxter#1/grasp");
  Perform(e, "youbot#2/approach object");
  Perform(e, "baxter#1/check");
  Perform(e, "baxter#1/classified faulty");
  EXPECT_TRUE(e.disabled(m.FindArc("baxter#1/classified na")));
  Perform(e, "baxter#1/faulty to box");
  Perform(e, "baxter#1/sorted faulty");
  for (const char* arc :
       {"pick object", "bring to operator", "announce pick up", "hand over", "put on table"})
    Perform(e, std::string("youbot#2/") + arc);
  RunBaxter(e, 2, "na");  // handed back to the operator
  EXPECT_TRUE(e.met(m.FindNode("baxter#2/operator checked")));
  RunYoubot(e, 3);
  RunBaxter(e, 3, "non faulty");
  EXPECT_FALSE(e.solved());
  EXPECT_TRUE(e.met(m.FindNode("end/all inspected")) == false);
  Perform(e, "end/all objects");
  // The final check by the operator.
  const std::vector<Step> steps = Suggest(e);
  ASSERT_EQ(steps.size(), 1u);
  EXPECT_EQ(steps[0].kind, StepKind::kDoAction);
  EXPECT_EQ(m.agent(steps[0].agents.front().agent).name, "operator");
  Perform(e, "end/final check");
  EXPECT_TRUE(e.solved());
  EXPECT_EQ(e.remaining_cost(), 0.0);
  // alternatives left behind (e.g. `faulty` of a non-faulty object) can no longer be reached
  EXPECT_EQ(e.remaining_cost(m.FindNode("baxter#1/in non faulty box")), kInfinity);
  for (GraphId g = 0; g < static_cast<GraphId>(m.graphs().size()); ++g)
    EXPECT_EQ(e.status(g), GraphStatus::kSolved) << m.graph(g).name;
}

TEST(Inspection, TheOperatorMayFetchAnObjectTheYoubotCannotGrasp) {
  Engine e(std::make_shared<const Model>(LoadModel(kModels + "inspection.yaml", 1)),
           EngineOptions{true});
  ASSERT_TRUE(e.MeetNode("youbot#1/obj in ws").ok());
  Perform(e, "youbot#1/approach object");
  ASSERT_TRUE(e.DoAction("youbot#1/pick object", "approach", "youbot_arm").ok());
  // The grasp fails; the operator steps in off the suggested path.
  ASSERT_TRUE(e.DoAction("youbot#1/operator fetches", "fetch object", "operator").ok());
  EXPECT_TRUE(e.disabled(e.model().FindArc("youbot#1/pick object")));
  EXPECT_TRUE(e.met(e.model().FindNode("youbot#1/human+obj")));
  Perform(e, "youbot#1/put on table");
  EXPECT_TRUE(e.met(e.model().FindNode("baxter#1/new object")));
}

TEST(Inspection, SequentialVariantHandlesObjectsOneAfterTheOther) {
  Engine e(std::make_shared<const Model>(LoadModel(kModels + "inspection_sequential.yaml", 2)),
           EngineOptions{true});
  const Model& m = e.model();
  EXPECT_EQ(m.concurrent().size(), 2u);
  EXPECT_TRUE(e.feasible(m.FindNode("flexhrc#1/obj in ws")));
  EXPECT_EQ(m.node(m.FindNode("flexhrc#2/obj in ws")).mirror_of, m.FindNode("flexhrc#1/inspected"));
  for (int k = 1; k <= 2; ++k) {
    const std::string g = "flexhrc#" + std::to_string(k) + "/";
    if (k == 1) {
      ASSERT_TRUE(e.MeetNode(g + "obj in ws").ok());
    }
    EXPECT_TRUE(e.met(m.FindNode(g + "obj in ws")));
    // one agent at a time: every step suggests exactly one action
    for (const char* arc :
         {"approach object", "pick object", "bring to operator", "announce pick up", "hand over",
          "put on table", "grasp", "check", "classified non faulty", "hand-over", "left arm box",
          "sorted non faulty"}) {
      int actions = 0;
      for (const Step& step : Suggest(e)) actions += step.kind != StepKind::kWait ? 1 : 0;
      EXPECT_LE(actions, 1) << arc;
      Perform(e, g + arc);
    }
  }
  Perform(e, "end/all objects");
  Perform(e, "end/final check");
  EXPECT_TRUE(e.solved());
}

}  // namespace
}  // namespace conchrc::planning
