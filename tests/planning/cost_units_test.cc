// Costs as exact integers of 1e-9 (planning/cost_units.h): which costs a file may give, what a
// hook's answer becomes, and the range check.
#include "planning/cost_units.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>

#include "planning/engine.h"
#include "planning/text_format.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

ModelSpec OneGraph(GraphSpec graph) {
  ModelSpec spec;
  spec.name = graph.name;
  spec.graphs.push_back(std::move(graph));
  return spec;
}

TEST(CostUnits, DecimalsWithAtMostNineDigitsAreExact) {
  EXPECT_EQ(ExactUnits(0.1), 100000);
  EXPECT_EQ(ExactUnits(2.5), 2500000);
  EXPECT_EQ(ExactUnits(-3.25), -3250000);
  EXPECT_EQ(ExactUnits(0.123456), 123456);
  EXPECT_EQ(ExactUnits(1e9), 1000000000000000);
  EXPECT_EQ(ExactUnits(0.0), 0);
  for (const double cost : {0.1, 0.07, 12.345, 0.000001, 999999999.999999})
    EXPECT_EQ(CostOf(*ExactUnits(cost)), cost) << cost;
}

TEST(CostUnits, MoreDigitsOrTooLargeOrNotFiniteAreRefused) {
  EXPECT_FALSE(ExactUnits(0.1234567));
  EXPECT_FALSE(ExactUnits(1e-7));
  EXPECT_FALSE(ExactUnits(1e9 + 1));
  EXPECT_FALSE(ExactUnits(std::sqrt(2.0)));
  EXPECT_FALSE(ExactUnits(INFINITY));
  EXPECT_FALSE(ExactUnits(NAN));
}

TEST(CostUnits, SumsAreExactDecimals) {
  // in doubles 0.1 + 0.2 is 0.30000000000000004 and (0.1 + 0.2) + 0.3 != 0.1 + (0.2 + 0.3)
  const CostUnits a = *ExactUnits(0.1), b = *ExactUnits(0.2), c = *ExactUnits(0.3);
  EXPECT_EQ(CostOf(a + b), 0.3);
  EXPECT_EQ((a + b) + c, a + (b + c));
  EXPECT_EQ(AddUnits(a, kInfiniteUnits), kInfiniteUnits);
  EXPECT_EQ(CostOf(kInfiniteUnits), INFINITY);
}

TEST(CostUnits, AHooksAnswerIsRoundedToTheNearestUnit) {
  EXPECT_EQ(UnitsOf(0.1234564), 123456);
  EXPECT_EQ(UnitsOf(0.1234566), 123457);
  EXPECT_EQ(UnitsOf(INFINITY), kInfiniteUnits);
  EXPECT_EQ(UnitsOf(1e30), UnitsOf(2e9));  // clamped: the range check refuses it
}

TEST(CostUnits, AFilesCostWithTenDecimalsIsRefusedWithFileAndLine) {
  try {
    BuildModel(OneGraph(ParseTextGraph("G 2 B\nA 0.1234567\nB 0\nh 1 B 1 -\nA\n", "ten.txt")));
    FAIL() << "accepted";
  } catch (const GraphError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("ten.txt:2"), std::string::npos) << what;
    EXPECT_NE(what.find("node 'A': cost 0.1234567"), std::string::npos) << what;
    EXPECT_NE(what.find("1e-6"), std::string::npos) << what;
  }
}

TEST(CostUnits, AYamlArcOrActionCostBeyondTheRangeIsRefused) {
  const std::string head =
      "conchrc_graph: 1\nname: t\nagents: [{name: r}]\ngraphs:\n  - name: g\n"
      "    nodes: [a, b]\n    arcs:\n";
  EXPECT_THROW(BuildModel(ParseYamlSpec(
                   head + "      - {name: h, children: [a], parent: b, cost: 2e9}\n", "t.yaml")),
               GraphError);
  EXPECT_THROW(
      BuildModel(ParseYamlSpec(head + "      - {name: h, children: [a], parent: b,\n"
                                      "         actions: [{name: x, agents: [r], cost: 0.5e-7}]}\n",
                               "t.yaml")),
      GraphError);
}

TEST(CostUnits, ADeepChainOfLargeCostsIsRefusedWithTheNode) {
  // 6000 nodes of 1e9: the root's cost can reach 6e12 > 4.6e12 (2^62 units of 1e-6)
  std::ostringstream text;
  text << "G 6000 n5999\n";
  for (int i = 0; i < 6000; ++i) text << 'n' << i << " 1000000000\n";
  for (int i = 1; i < 6000; ++i) text << 'h' << i << " 1 n" << i << " 0 -\nn" << i - 1 << '\n';
  const auto model =
      std::make_shared<const Model>(BuildModel(OneGraph(ParseTextGraph(text.str(), "c.txt"))));
  try {
    Engine engine(model);
    FAIL() << "accepted";
  } catch (const CostRangeError& error) {
    const std::string what = error.what();
    EXPECT_NE(what.find("'G/n4600'"), std::string::npos) << what;
    const std::invalid_argument& base = error;  // the CLI's exit 2
    EXPECT_NE(std::string(base.what()).find("64-bit"), std::string::npos);
  }
}

TEST(CostUnits, AHookBeyondTheRangeIsRefusedAndTheOldCostsStay) {
  const auto model = std::make_shared<const Model>(BuildModel(
      ParseYamlSpec("conchrc_graph: 1\nname: t\nagents: [{name: r}]\ngraphs:\n  - name: g\n"
                    "    nodes: [a, b]\n    arcs:\n      - {name: h, children: [a], parent: b,\n"
                    "         actions: [{name: x, agents: [r], cost: 0.25}]}\n",
                    "t.yaml")));
  Engine engine(model);
  EXPECT_EQ(engine.remaining_cost(), 0.25);
  EXPECT_THROW(engine.SetActionCostFn([](const Model&, ActionId, AgentId) { return 1e10; }),
               CostRangeError);
  EXPECT_EQ(engine.remaining_cost(), 0.25);
  engine.SetActionCostFn([](const Model&, ActionId, AgentId) { return 0.1 + 0.2; });
  EXPECT_EQ(engine.remaining_cost(), 0.3);  // 0.30000000000000004 rounded to 1e-6
}

}  // namespace
}  // namespace conchrc::planning
