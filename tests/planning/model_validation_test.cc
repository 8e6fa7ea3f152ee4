// Checks across the graphs of a ModelSpec (planning/model_validation.h), called directly.
#include "planning/model_validation.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "planning/text_format.h"
#include "planning/yaml_format.h"

namespace conchrc::planning::internal {
namespace {

TEST(ModelValidation, GivesEachGraphsRootAndResolvedArcs) {
  const ModelSpec spec = ParseYamlSpec(
      "conchrc_graph: 1\nname: m\ngraphs:\n"
      "  - {name: g, nodes: [a, b, c], arcs: [{name: h, children: [a, b], parent: c, lower: l}]}\n"
      "  - {name: l, nodes: [p, q], arcs: [{name: k, children: [p], parent: q}]}\n",
      "m.yaml");
  std::vector<std::string> warnings;
  ScratchArena scratch;
  const ValidatedSpecs validated = ValidateModelSpec(spec, IndexSpecs(spec), &warnings, &scratch);
  EXPECT_TRUE(warnings.empty());
  EXPECT_EQ(validated.roots.at("g"), 2);
  EXPECT_EQ(validated.roots.at("l"), 1);
  const ResolvedArcs& g = validated.resolved.at(&spec.graphs[0]);
  EXPECT_EQ(std::vector<int>(g.parent.begin(), g.parent.end()), std::vector<int>{2});
  EXPECT_EQ(std::vector<int>(g.children.begin(), g.children.end()), (std::vector<int>{0, 1}));
}

TEST(ModelValidation, ADeclaredRootIsTakenWithAWarningNamingTheOthers) {
  ModelSpec spec;
  spec.name = "t";
  spec.graphs.push_back(ParseTextGraph("G 3 B\nA 0\nB 0\nX 0\nh 1 B 1 -\nA\n", "t.txt"));
  std::vector<std::string> warnings;
  ScratchArena scratch;
  const ValidatedSpecs validated = ValidateModelSpec(spec, IndexSpecs(spec), &warnings, &scratch);
  EXPECT_EQ(validated.roots.at("G"), 1);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_NE(warnings[0].find("'X'"), std::string::npos) << warnings[0];
}

TEST(ModelValidation, DuplicateAgentsAndAnUnknownTerminationAreNamed) {
  const auto error_of = [](const std::string& yaml) -> std::string {
    const ModelSpec spec = ParseYamlSpec(yaml, "m.yaml");
    std::vector<std::string> warnings;
    ScratchArena scratch;
    try {
      (void)ValidateModelSpec(spec, IndexSpecs(spec), &warnings, &scratch);
    } catch (const GraphError& error) {
      return error.what();
    }
    return "";
  };
  const std::string graph =
      "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: "
      "[a], parent: b}]}\n";
  EXPECT_NE(error_of("conchrc_graph: 1\nname: m\nagents: [{name: r}, {name: r}]\n" + graph)
                .find("duplicate agent 'r'"),
            std::string::npos);
  EXPECT_NE(error_of("conchrc_graph: 1\nname: m\ntermination: nope\n" + graph)
                .find("unknown termination graph 'nope'"),
            std::string::npos);
}

}  // namespace
}  // namespace conchrc::planning::internal
