// The original library's text format, including its known defects (which must not recur here).
#include "planning/text_format.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/traversal.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

const std::string kData = std::string(CONCHRC_TEST_DATA_DIR) + "/planning/";

TEST(TextFormat, LoadsTheIssueExampleWithItsHierarchicalCheck) {
  const Model model = LoadModel(kData + "inspect.txt");
  ASSERT_EQ(model.graphs().size(), 2u);
  EXPECT_EQ(model.graph(model.top()).name, "Inspect");
  EXPECT_EQ(model.node(model.graph(model.top()).root).name, "Sorted");
  const ArcId check = model.FindArc("Inspect/hCheck");
  ASSERT_NE(check, kNone);
  const GraphId lower = model.arc(check).lower;
  ASSERT_NE(lower, kNone);
  EXPECT_EQ(model.graph(lower).spec_name, "QrCheck");
  EXPECT_EQ(model.graph(lower).depth, 1);
  // M1: the only child maps to the only leaf; M2: parent <-> lower root.
  const NodeId held = model.FindNode("QrCheck/Held");
  ASSERT_NE(held, kNone);
  EXPECT_EQ(model.node(held).mirror_of, model.FindNode("Inspect/Part_inGripper"));
  EXPECT_FALSE(model.node(held).entangled);
  EXPECT_EQ(model.node(model.graph(lower).root).refined_root_of, check);
  EXPECT_EQ(model.arcs().size(), 7u);
  EXPECT_EQ(model.nodes().size(), 8u);
}

TEST(TextFormat, HierarchicalRunSolvesThroughTheLowerLayer) {
  Engine engine(std::make_shared<const Model>(LoadModel(kData + "inspect.txt")));
  // Remaining cost: hPick 2 + QrCheck (hToCam 1 + hRead 1, in place of hCheck's own 1) +
  // hPlaceRobot 2 + hDone 0 (the original library's substitution).
  EXPECT_EQ(engine.remaining_cost(), 6.0);
  ASSERT_TRUE(engine.MeetNode("Part_onTable").ok());
  ASSERT_TRUE(engine.SolveArc("hPick").ok());
  const ArcId check = engine.model().FindArc("hCheck");
  EXPECT_FALSE(engine.arc_feasible(check));  // Part_inGripper not met yet
  ASSERT_TRUE(engine.MeetNode("Part_inGripper").ok());
  EXPECT_TRUE(engine.met(engine.model().FindNode("Held")));  // mirrored at once
  EXPECT_TRUE(engine.arc_feasible(check));                   // its lower graph is feasible
  ASSERT_TRUE(engine.SolveArc("hToCam").ok());
  ASSERT_TRUE(engine.MeetNode("AtCamera").ok());
  ASSERT_TRUE(engine.SolveArc("hRead").ok());
  ASSERT_TRUE(engine.MeetNode("Checked").ok());
  EXPECT_TRUE(engine.solved(check));
  EXPECT_TRUE(engine.met(engine.model().FindNode("Part_checked")));  // M2
  ASSERT_TRUE(engine.SolveArc("hPlaceHuman").ok());  // an override: the human alternative
  EXPECT_TRUE(engine.disabled(engine.model().FindArc("hPlaceRobot")));
  ASSERT_TRUE(engine.MeetNode("Part_inBoxA").ok());
  ASSERT_TRUE(engine.SolveArc("hDone").ok());
  ASSERT_TRUE(engine.MeetNode("Sorted").ok());
  EXPECT_TRUE(engine.solved());
  EXPECT_EQ(engine.remaining_cost(), 0.0);
}

TEST(TextFormat, OlderVariantWithoutLowerAndAnyWhitespace) {
  const Model model = LoadModel(kData + "old_variant.txt");
  EXPECT_EQ(model.nodes().size(), 3u);
  EXPECT_EQ(model.arcs().size(), 2u);
  EXPECT_EQ(model.node(model.FindNode("B")).cost, 2.0);
  EXPECT_EQ(model.arc(model.FindArc("hTop")).cost, 0.5);
}

TEST(TextFormat, LowerResolvesFromTheTopFolderThenBesideTheIncludingFile) {
  const Model model = LoadModel(kData + "hier/top.txt");
  // top -> sub/middle (top folder) -> leaf (top folder, not sub/) and beside (sub/ only)
  EXPECT_NE(model.FindGraph("Middle"), kNone);
  EXPECT_NE(model.FindGraph("Leaf"), kNone);
  EXPECT_NE(model.FindGraph("Beside"), kNone);
  EXPECT_EQ(model.graph(model.FindGraph("Leaf")).depth, 2);
  Engine engine(std::make_shared<const Model>(model));
  for (const char* event : {"Start"}) ASSERT_TRUE(engine.MeetNode(event).ok());
  ASSERT_TRUE(engine.SolveArc("hL").ok());
  ASSERT_TRUE(engine.MeetNode("L_done").ok());  // solves hM1, meets M_mid
  EXPECT_TRUE(engine.met(engine.model().FindNode("M_mid")));
  ASSERT_TRUE(engine.SolveArc("hB").ok());
  ASSERT_TRUE(engine.MeetNode("B_done").ok());  // solves hM2 -> M_done -> hWork -> Done
  EXPECT_TRUE(engine.solved());
}

TEST(TextFormat, CommentsDoNotCrash) {
  // The original library crashes on '#' lines.
  const GraphSpec graph =
      ParseTextGraph("# a comment\nG 2 B\n# another\nA 0\nB 0\nh 1 B 1 -\nA\n", "inline.txt");
  EXPECT_EQ(graph.nodes.size(), 2u);
  EXPECT_EQ(graph.arcs.size(), 1u);
}

TEST(TextFormat, HierarchicalAlternativeFollowedByAnotherAlternativeOfTheSameParent) {
  // The original reads freed memory here. Both alternatives must work, in both orders.
  for (const bool take_flat : {false, true}) {
    Engine engine(std::make_shared<const Model>(LoadModel(kData + "alt_after_hier.txt")));
    ASSERT_TRUE(engine.MeetNode("Start").ok());
    ASSERT_TRUE(engine.SolveArc("hStart").ok());
    ASSERT_TRUE(engine.MeetNode("Mid").ok());
    EXPECT_TRUE(engine.arc_feasible(engine.model().FindArc("hGoalHier")));
    EXPECT_TRUE(engine.arc_feasible(engine.model().FindArc("hGoalFlat")));
    if (take_flat) {
      ASSERT_TRUE(engine.SolveArc("hGoalFlat").ok());
      EXPECT_TRUE(engine.disabled(engine.model().FindArc("hGoalHier")));
      EXPECT_EQ(engine.status(engine.model().FindGraph("QrCheck")), GraphStatus::kInactive);
      ASSERT_TRUE(engine.MeetNode("Goal").ok());
    } else {
      ASSERT_TRUE(engine.SolveArc("hToCam").ok());
      ASSERT_TRUE(engine.MeetNode("AtCamera").ok());
      ASSERT_TRUE(engine.SolveArc("hRead").ok());
      ASSERT_TRUE(engine.MeetNode("Checked").ok());
      EXPECT_TRUE(engine.solved(engine.model().FindArc("hGoalHier")));
    }
    EXPECT_TRUE(engine.solved());
  }
}

struct MalformedCase {
  const char* file;
  int line;
  const char* fragment;
};

class MalformedText : public testing::TestWithParam<MalformedCase> {};

TEST_P(MalformedText, GivesItsMessageAndLine) {
  const MalformedCase& c = GetParam();
  const std::string path = kData + "malformed/" + c.file;
  try {
    (void)LoadModel(path);
    FAIL() << "no error for " << c.file;
  } catch (const GraphError& error) {
    EXPECT_EQ(error.file(), path);
    EXPECT_EQ(error.line(), c.line) << error.what();
    EXPECT_NE(std::string(error.what()).find(c.fragment), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find(path + ":" + std::to_string(c.line) + ":"),
              std::string::npos);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Cases, MalformedText,
    testing::Values(MalformedCase{"node_count_high_lines.txt", 5, "more 'NODE COST' lines"},
                    MalformedCase{"node_count_low_lines.txt", 5, "NODE_COUNT is 4"},
                    MalformedCase{"child_count.txt", 7, "CHILD_COUNT is 2"},
                    MalformedCase{"child_count_extra.txt", 9, "more child lines follow"},
                    MalformedCase{"truncated.txt", 7, "file ends after 0 children"},
                    MalformedCase{"bad_cost.txt", 3, "not a 'NODE COST' line"},
                    MalformedCase{"unknown_child.txt", 8, "unknown child node 'X'"},
                    MalformedCase{"unknown_parent.txt", 7, "unknown parent node 'Y'"},
                    MalformedCase{"unknown_root.txt", 1, "unknown root node 'Z'"},
                    MalformedCase{"duplicate_node.txt", 4, "duplicate node 'B'"},
                    MalformedCase{"duplicate_arc.txt", 7, "duplicate hyper-arc 'h1'"},
                    MalformedCase{"missing_lower.txt", 5,
                                  "lower-layer file 'no_such_graph.txt' not found"},
                    MalformedCase{"self_lower.txt", 5, "cycle of lower layers"},
                    MalformedCase{"no_root.txt", 1, "root 'B' is a child"},
                    MalformedCase{"cycle.txt", 10, "cycle"},
                    MalformedCase{"unreachable.txt", 4, "cannot be reached from the leaves"}),
    [](const testing::TestParamInfo<MalformedCase>& param_info) {
      std::string name = param_info.param.file;
      return name.substr(0, name.find('.'));
    });

TEST(TextFormat, TakesTheDeclaredRootAndNamesTheNodesThatCannotContribute) {
  const Model model = LoadModel(kData + "declared_root.txt");
  EXPECT_EQ(model.node(model.graph(model.top()).root).name, "BallsPlaced");
  ASSERT_EQ(model.warnings().size(), 1u);
  const std::string& warning = model.warnings().front();
  EXPECT_NE(warning.find(kData + "declared_root.txt:4:"), std::string::npos) << warning;
  EXPECT_NE(warning.find("3 node(s) cannot contribute"), std::string::npos) << warning;
  for (const char* name : {"'Spare_Box'", "'Ball3_inBox'", "'Unused_Ball3'"})
    EXPECT_NE(warning.find(name), std::string::npos) << name << " in " << warning;
  const std::string named = warning.substr(warning.find("cannot contribute to it:"));
  for (const char* name : {"'BallsPlaced'", "'Ball1_inBox'", "'Ball2_onTable'"})
    EXPECT_EQ(named.find(name), std::string::npos) << name << " in " << warning;
  // the root's cost ignores them: BallsPlaced 0 + h2 1 + Ball1_inBox (1 + h1 2)
  Engine engine(std::make_shared<const Model>(model));
  EXPECT_EQ(engine.remaining_cost(), 4.0);
  for (const char* event : {"Ball1_onTable", "Ball2_onTable"})
    ASSERT_TRUE(engine.MeetNode(event).ok());
  ASSERT_TRUE(engine.SolveArc("h1").ok());
  ASSERT_TRUE(engine.MeetNode("Ball1_inBox").ok());
  ASSERT_TRUE(engine.SolveArc("h2").ok());
  ASSERT_TRUE(engine.MeetNode("BallsPlaced").ok());
  EXPECT_TRUE(engine.solved());
}

TEST(TextFormat, AGraphWithOneRootHasNoWarning) {
  EXPECT_TRUE(LoadModel(kData + "inspect.txt").warnings().empty());
}

TEST(TextFormat, YamlStillRejectsSeveralRoots) {
  const std::string yaml =
      "conchrc_graph: 1\nname: m\ngraphs:\n  - name: g\n    root: B\n    nodes: [A, B, C]\n"
      "    arcs:\n      - {name: h, children: [A], parent: B}\n";
  EXPECT_THROW((void)BuildModel(ParseYamlSpec(yaml, "inline.yaml")), GraphError);
}

TEST(TextFormat, SameNamedLowerGraphsInTwoFoldersResolveByPath) {
  const Model model = LoadModel(kData + "two_folders/Cabinets.txt");
  const GraphId base = model.arc(model.FindArc("Cabinets/hBase")).lower;
  const GraphId wall = model.arc(model.FindArc("Cabinets/hWall")).lower;
  ASSERT_NE(base, kNone);
  ASSERT_NE(wall, kNone);
  EXPECT_EQ(model.graph(base).spec_name, "Plate_Assembly");
  EXPECT_EQ(model.graph(wall).spec_name, "Plate_Assembly@Wall");
  EXPECT_EQ(model.graph(base).end_node - model.graph(base).first_node, 2);  // Base/Plate.txt
  EXPECT_EQ(model.graph(wall).end_node - model.graph(wall).first_node, 3);  // Wall/Plate.txt
  // substitution: hKitchen 1 + Base's graph (hScrew 2) + Wall's (hHang 3 + hFix 4)
  Engine engine(std::make_shared<const Model>(model));
  EXPECT_EQ(engine.remaining_cost(), 10.0);
  EXPECT_EQ(engine.remaining_cost(model.FindNode("Cabinets/WallDone")), 7.0);
}

// Hand-derived costs (substitution, the original library's rule: a refined hyper-arc costs its
// lower graph's minimum path cost, the sum of the node and arc costs of its cheapest derivation,
// lower leaves included, in place of its own cost).
//   Low:  L_root 1 + min(hL2 1 + L_int 1 + hL1 3 + L_leaf 2, hL2alt 10 + L_leaf 2) = 1 + 7 = 8
//   Mid:  M_root 3 + hM2 2 + M_int 2 + min(Low 8 + M_leaf 1, hM1alt 20 + M_leaf 1) = 16
//   Nested: T_root 3 + hB 5 + T_mid 2 + Mid 16 + T_leaf 1 = 27   (hA's own 4 not counted)
TEST(TextFormat, RefinedArcsCountTheirLowerGraphsCostInPlaceOfTheirOwn) {
  const auto model = std::make_shared<const Model>(LoadModel(kData + "costs/Nested.txt"));
  EXPECT_EQ(model->refined_arc_cost(), RefinedArcCost::kSubstitute);
  Engine engine(model);
  EXPECT_EQ(engine.remaining_cost(model->FindNode("Low/L_root")), 8.0);
  EXPECT_EQ(engine.remaining_cost(model->FindNode("Mid/M_int")), 11.0);
  EXPECT_EQ(engine.remaining_cost(model->FindNode("Mid/M_root")), 16.0);
  EXPECT_EQ(engine.remaining_cost(model->FindNode("Nested/T_mid")), 19.0);
  EXPECT_EQ(engine.remaining_cost(), 27.0);
  EXPECT_EQ(SelectedPath(engine, model->top()).cost, 27.0);
  // T_leaf met: its mirrors M_leaf and L_leaf are met too, their own costs stop counting:
  // Low 1 + min(1 + 1 + 3, 10) = 6, M_int 2 + 6, M_root 3 + 2 + 8, T_mid 2 + 13, T_root 3 + 5 + 15
  ASSERT_TRUE(engine.MeetNode("T_leaf").ok());
  EXPECT_EQ(engine.remaining_cost(model->FindNode("Low/L_root")), 6.0);
  EXPECT_EQ(engine.remaining_cost(), 23.0);
  const std::vector<double> scratch = engine.CostsFromScratch();
  for (NodeId n = 0; n < static_cast<NodeId>(model->nodes().size()); ++n)
    EXPECT_EQ(engine.remaining_cost(n), scratch[static_cast<std::size_t>(n)]);
}

// The n-leg table assembly with a lower graph per leg connection: the flat table's cheapest cost
// is n + 2 (TableAssemblyGraph); refining each leg's connection arc (cost 1) by a one-arc lower
// graph of cost 1 keeps it n + 2 (the original's figure; the additive reading gave 2n + 2).
std::string HierarchicalTable(int legs, const std::string& dir) {
  GraphSpec graph = TableAssemblyGraph(legs);
  for (ArcSpec& arc : graph.arcs) {
    const std::string suffix = "_connect";
    if (arc.name.size() > suffix.size() &&
        arc.name.compare(arc.name.size() - suffix.size(), suffix.size(), suffix) == 0)
      arc.lower = "Connect";
  }
  std::ofstream(dir + "/Connect.txt") << "Connect 3 Connected\nLeg 0\nPlate 0\nConnected 0\n"
                                         "hScrew 2 Connected 1 -\nLeg\nPlate\n";
  return ToTextFormat(graph);
}

TEST(TextFormat, HierarchicalTableCostsNPlusTwo) {
  const std::string dir = testing::TempDir() + "/conchrc_hier_table";
  std::filesystem::create_directories(dir);
  for (int legs = 1; legs <= 4; ++legs) {
    const std::string path = dir + "/Table" + std::to_string(legs) + ".txt";
    std::ofstream(path) << HierarchicalTable(legs, dir);
    const auto model = std::make_shared<const Model>(LoadModel(path));
    int refined = 0;
    for (const Arc& arc : model->arcs()) refined += arc.lower != kNone ? 1 : 0;
    EXPECT_EQ(refined, legs);
    Engine engine(model);
    EXPECT_EQ(engine.remaining_cost(), legs + 2.0) << legs << " legs";
  }
}

// Issue 20: 5,200 nested lower-layer files and a YAML model nested 7,400 deep overflowed the
// call stack; loading and building are iterative now.
TEST(TextFormat, ThousandsOfNestedLowerLayerFilesLoad) {
  const std::string dir = testing::TempDir() + "/conchrc_nested_text";
  std::filesystem::create_directories(dir);
  const int depth = 5500;
  for (int k = 0; k < depth; ++k) {
    std::ofstream out(dir + "/L" + std::to_string(k) + ".txt");
    out << 'L' << k << " 2 b\na 0\nb 0\nh 1 b 1 ";
    if (k + 1 < depth) {
      out << 'L' << k + 1;
    } else {
      out << '-';
    }
    out << "\na\n";
  }
  const auto model = std::make_shared<const Model>(LoadModel(dir + "/L0.txt"));
  EXPECT_EQ(model->graphs().size(), static_cast<std::size_t>(depth));
  EXPECT_EQ(model->graph(model->FindGraph("L5499")).depth, depth - 1);
  Engine engine(model);
  EXPECT_EQ(engine.remaining_cost(), 1.0);  // substitution all the way down to L5499's h
}

TEST(TextFormat, YamlModelNestedThousandsDeepBuilds) {
  std::ostringstream yaml;
  yaml << "conchrc_graph: 1\nname: deep\ngraphs:\n";
  const int depth = 7600;
  for (int k = 0; k < depth; ++k) {
    yaml << "  - {name: L" << k << ", nodes: [a, b], arcs: [{name: h, children: [a], parent: b, "
         << "cost: 1";
    if (k + 1 < depth) yaml << ", lower: L" << k + 1;
    yaml << "}]}\n";
  }
  const Model model = BuildModel(ParseYamlSpec(yaml.str(), "deep.yaml"));
  EXPECT_EQ(model.graphs().size(), static_cast<std::size_t>(depth));
  EXPECT_EQ(model.graph(model.FindGraph("L7599")).depth, depth - 1);
}

TEST(TextFormat, ErrorsDeriveFromInvalidArgument) {
  EXPECT_THROW((void)LoadModel(kData + "malformed/unknown_child.txt"), std::invalid_argument);
  EXPECT_THROW((void)LoadModel(kData + "does_not_exist.txt"), std::invalid_argument);
  EXPECT_THROW((void)LoadModel(kData + "inspect.json"), std::invalid_argument);
}

TEST(TextFormat, RoundTripsThroughTheWriter) {
  const GraphSpec graph =
      ParseTextGraph("G 3 C\nA 1\nB 2\nC 0\nh1 1 B 1.5 -\nA\nh2 2 C 3 -\nA\nB\n", "inline.txt");
  const GraphSpec again = ParseTextGraph(ToTextFormat(graph), "again.txt");
  ASSERT_EQ(again.nodes.size(), 3u);
  ASSERT_EQ(again.arcs.size(), 2u);
  EXPECT_EQ(again.arcs[0].cost, 1.5);
  EXPECT_EQ(again.arcs[1].children, (std::vector<std::string>{"A", "B"}));
}

}  // namespace
}  // namespace conchrc::planning
