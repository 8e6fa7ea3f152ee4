// The synthetic graph generators.
#include "planning/generator.h"

#include <gtest/gtest.h>

#include <memory>
#include <set>

#include "planning/engine.h"
#include "planning/text_format.h"
#include "planning/traversal.h"

namespace conchrc::planning {
namespace {

TEST(Generator, TableAssemblyHasTheOriginalShape) {
  for (const int legs : {1, 4, 9, 10}) {
    const Model model = BuildModel(TableAssembly(legs));
    EXPECT_EQ(model.nodes().size(), static_cast<std::size_t>(3 + 3 * legs));
    EXPECT_EQ(model.arcs().size(), static_cast<std::size_t>(2 + 5 * legs));
    EXPECT_EQ(model.node(model.graph(model.top()).root).name, "Table_FinalPose");
    // a named spec: a range-for over TableAssembly(legs).graphs[0].nodes read a destroyed
    // temporary (the temporary's life is not extended through operator[]; found by ASan)
    const ModelSpec spec = TableAssembly(legs);
    for (const NodeSpec& node : spec.graphs[0].nodes) EXPECT_EQ(node.cost, 0.0);
    EXPECT_EQ(Engine(std::make_shared<const Model>(model)).remaining_cost(), legs + 2.0);
  }
  const Model nine = BuildModel(TableAssembly(9));
  EXPECT_EQ(nine.nodes().size(), 30u);
  EXPECT_EQ(nine.arcs().size(), 47u);
  const ArcId human = nine.FindArc("Leg3_connectHuman");
  ASSERT_NE(human, kNone);
  EXPECT_EQ(nine.arc(human).cost, 5.0);
  EXPECT_EQ(nine.node(nine.arc(human).children[1]).name, "Leg2_Plate_connected");
}

TEST(Generator, TableAssemblyRoundTripsThroughTheOriginalTextFormat) {
  const GraphSpec spec = TableAssemblyGraph(10);
  const GraphSpec parsed = ParseTextGraph(ToTextFormat(spec), "table10.txt");
  EXPECT_EQ(parsed.nodes.size(), spec.nodes.size());
  EXPECT_EQ(parsed.arcs.size(), spec.arcs.size());
}

TEST(Generator, TableAssemblySolvesAlongTheSuggestions) {
  Engine e(std::make_shared<const Model>(BuildModel(TableAssembly(10))), EngineOptions{true});
  for (int step = 0; step < 200 && !e.solved(); ++step) {
    const std::vector<Step> steps = Suggest(e);
    ASSERT_FALSE(steps.empty());
    const Step& s = steps.front();
    ASSERT_TRUE((s.kind == StepKind::kMeetNode ? e.MeetNode(s.node) : e.SolveArc(s.arc)).ok());
  }
  EXPECT_TRUE(e.solved());
}

TEST(Generator, WideAndDeepHierarchies) {
  const Model wide = BuildModel(WideHierarchy(50));
  EXPECT_GE(wide.nodes().size(), 250u);
  EXPECT_EQ(wide.graphs().size(), 51u);
  Engine w(std::make_shared<const Model>(wide));
  // each work item: its lower graph (step 1 + mid 1 + finish 1) = 3 in place of the arc's 1
  EXPECT_EQ(w.remaining_cost(), 50 * 3.0);
  ModelSpec additive = WideHierarchy(50);
  additive.refined_arc_cost = RefinedArcCost::kAdditive;  // refined 1 + lower 3
  EXPECT_EQ(Engine(std::make_shared<const Model>(BuildModel(additive))).remaining_cost(), 200.0);

  const Model deep = BuildModel(DeepHierarchy(20, 5));
  EXPECT_EQ(deep.graphs().size(), 20u);
  EXPECT_EQ(deep.graph(static_cast<GraphId>(deep.graphs().size() - 1)).depth, 19);
  Engine d(std::make_shared<const Model>(deep), EngineOptions{true});
  for (int step = 0; step < 1000 && !d.solved(); ++step) {
    const std::vector<Step> steps = Suggest(d);
    ASSERT_FALSE(steps.empty());
    const Step& s = steps.front();
    ASSERT_TRUE((s.kind == StepKind::kMeetNode ? d.MeetNode(s.node) : d.SolveArc(s.arc)).ok());
  }
  EXPECT_TRUE(d.solved());
}

TEST(Generator, RandomIsDeterministicAndValid) {
  RandomGraphOptions options;
  options.nodes = 200;
  options.window = 10;
  options.lower_probability = 0.2;
  const ModelSpec a = RandomModel(options, 42), b = RandomModel(options, 42);
  ASSERT_EQ(a.graphs.size(), b.graphs.size());
  EXPECT_EQ(ToTextFormat(a.graphs[0]), ToTextFormat(b.graphs[0]));
  EXPECT_NO_THROW((void)BuildModel(a));
}

TEST(Generator, RandomWithBoundedSharingNeedsNoNodeTwiceAndItsCostsStaySmall) {
  RandomGraphOptions options;
  options.nodes = 20000;
  options.window = 16;
  options.max_actions = 1;
  options.max_parents = 1;
  const auto model = std::make_shared<const Model>(BuildModel(RandomModel(options, 7)));
  std::size_t arcs_with_children = 0;
  for (NodeId n = 0; n < static_cast<NodeId>(model->nodes().size()); ++n) {
    std::set<NodeId> parents;
    for (ArcId a : model->node(n).out_arcs) parents.insert(model->arc(a).parent);
    EXPECT_LE(parents.size(), 1u) << model->QualifiedName(n);
    arcs_with_children += model->node(n).in_arcs.size();
  }
  EXPECT_GT(arcs_with_children, model->nodes().size() / 2);
  // every remaining cost is at most the sum of all costs: 4 per node, arc and action at most
  const Engine engine(model);
  const double bound = 4.0 * static_cast<double>(model->nodes().size() + 2 * model->arcs().size());
  EXPECT_LE(engine.remaining_cost(), bound);
  EXPECT_GT(engine.remaining_cost(), 0.0);
}

}  // namespace
}  // namespace conchrc::planning
