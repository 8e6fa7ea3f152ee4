// The indices Model::Link derives (planning/model_links.cc): arc lists, leaves, mirrors and the
// cost dependencies' topological order.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "planning/cost_forest.h"
#include "planning/generator.h"
#include "planning/model.h"
#include "planning/text_format.h"
#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

void ExpectLinked(const Model& m) {
  ASSERT_EQ(m.topological_order().size(), m.nodes().size());
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n) {
    EXPECT_EQ(m.topological_order()[static_cast<std::size_t>(m.rank(n))], n);
    const Node& node = m.node(n);
    EXPECT_EQ(node.leaf, node.in_arcs.empty()) << m.QualifiedName(n);
    for (ArcId a : node.in_arcs) EXPECT_EQ(m.arc(a).parent, n);
    for (ArcId a : node.out_arcs) {
      const std::span<const NodeId> children = m.arc(a).children;
      EXPECT_NE(std::find(children.begin(), children.end(), n), children.end());
    }
    if (node.mirror_of != kNone) {
      const std::span<const NodeId> mirrors = m.node(node.mirror_of).mirrors;
      EXPECT_NE(std::find(mirrors.begin(), mirrors.end(), n), mirrors.end());
    }
    // every node whose cost reads n's comes after n
    ForEachCostDependent(m, n, [&](NodeId d) { EXPECT_LT(m.rank(n), m.rank(d)); });
  }
  for (GraphId g = 0; g < static_cast<GraphId>(m.graphs().size()); ++g)
    for (NodeId leaf : m.graph(g).leaves) EXPECT_TRUE(m.node(leaf).leaf);
}

TEST(ModelLinks, ArcListsLeavesMirrorsAndOrderAgree) {
  ExpectLinked(BuildModel(TableAssembly(6)));
  ExpectLinked(BuildModel(WideHierarchy(8)));
  ExpectLinked(BuildModel(DeepHierarchy(5, 4)));
  ModelSpec additive = DeepHierarchy(5, 4);
  additive.refined_arc_cost = RefinedArcCost::kAdditive;
  ExpectLinked(BuildModel(additive));
  RandomGraphOptions options;
  options.nodes = 40;
  options.lower_probability = 0.4;
  ExpectLinked(BuildModel(RandomModel(options, 3)));
}

// Every node and arc is found by its qualified name, and by its short name exactly when that name
// is unique in the model (else the lookup says it is ambiguous): the name indices agree with a
// count of the names, whichever graph's index the validation handed over (model.h, IndexSeed).
void ExpectNamesFound(const Model& m) {
  std::map<std::string_view, int> node_names, arc_names;
  for (const Node& node : m.nodes()) ++node_names[node.name];
  for (const Arc& arc : m.arcs()) ++arc_names[arc.name];
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n) {
    EXPECT_EQ(m.FindNode(m.QualifiedName(n)), n) << m.QualifiedName(n);
    bool ambiguous = true;
    const NodeId found = m.FindNode(m.node(n).name, &ambiguous);
    if (node_names[m.node(n).name] == 1) {
      EXPECT_EQ(found, n) << m.QualifiedName(n);
      EXPECT_FALSE(ambiguous);
    } else {
      EXPECT_EQ(found, kNone) << m.QualifiedName(n);
      EXPECT_TRUE(ambiguous);
    }
  }
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs().size()); ++a) {
    EXPECT_EQ(m.FindArc(m.QualifiedArcName(a)), a) << m.QualifiedArcName(a);
    bool ambiguous = true;
    const ArcId found = m.FindArc(m.arc(a).name, &ambiguous);
    EXPECT_EQ(found, arc_names[m.arc(a).name] == 1 ? a : kNone) << m.QualifiedArcName(a);
    EXPECT_EQ(ambiguous, arc_names[m.arc(a).name] > 1);
  }
  EXPECT_EQ(m.FindNode("no such node"), kNone);
  EXPECT_EQ(m.FindArc("no such arc"), kNone);
}

TEST(ModelLinks, NameIndicesFindEveryNameOfEveryShape) {
  ExpectNamesFound(BuildModel(TableAssembly(6)));
  ExpectNamesFound(BuildModel(WideHierarchy(8)));
  ExpectNamesFound(BuildModel(DeepHierarchy(5, 4)));
  RandomGraphOptions options;
  options.nodes = 60;
  options.lower_probability = 0.4;
  ExpectNamesFound(BuildModel(RandomModel(options, 3)));
  // per-object graphs, per-object nodes (renamed "name#k"), entanglements, a termination graph
  ExpectNamesFound(LoadModel(std::string(CONCHRC_MODELS_DIR) + "/graphs/inspection.yaml", 3));
  // the biggest graph is a lower graph used twice: only its first instance has the spec's ids
  ExpectNamesFound(BuildModel(ParseYamlSpec(R"(
conchrc_graph: 1
name: m
graphs:
  - name: top
    nodes: [a, b, c, done]
    arcs:
      - {name: h1, children: [a], parent: c, lower: low}
      - {name: h2, children: [b], parent: done, lower: low}
      - {name: h3, children: [c], parent: done}
  - name: low
    nodes: [x, y, z, w, v, u]
    arcs:
      - {name: k1, children: [x], parent: y}
      - {name: k2, children: [y, z], parent: w}
      - {name: k3, children: [w, v], parent: u}
)",
                                            "m.yaml")));
}

TEST(ModelLinks, ACopyHasItsOwnNamesAndFileNames) {
  auto original = std::make_unique<Model>(
      LoadModel(std::string(CONCHRC_MODELS_DIR) + "/graphs/inspection.yaml", 2));
  std::vector<std::string> names, files;
  for (const Node& node : original->nodes()) {
    names.emplace_back(node.name);
    files.emplace_back(node.where.file);
  }
  for (const Arc& arc : original->arcs()) names.emplace_back(arc.name);
  for (const Action& action : original->actions()) names.emplace_back(action.name);
  const Model copy = *original;
  Model assigned;
  assigned = *original;
  original.reset();  // the copies must not read the original's arena
  for (const Model* m : std::vector<const Model*>{&copy, &assigned}) {
    std::size_t i = 0;
    for (const Node& node : m->nodes()) {
      EXPECT_EQ(node.where.file, files[i]);
      EXPECT_EQ(node.name, names[i++]);
    }
    for (const Arc& arc : m->arcs()) EXPECT_EQ(arc.name, names[i++]);
    for (const Action& action : m->actions()) EXPECT_EQ(action.name, names[i++]);
    ExpectNamesFound(*m);
  }
  EXPECT_NE(files.front().find("inspection.yaml"), std::string::npos);
}

}  // namespace
}  // namespace conchrc::planning
