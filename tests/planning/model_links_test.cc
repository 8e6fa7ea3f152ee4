// The indices Model::Link derives (planning/model_links.cc): arc lists, leaves, mirrors and the
// cost dependencies' topological order.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "planning/cost_forest.h"
#include "planning/generator.h"
#include "planning/model.h"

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

}  // namespace
}  // namespace conchrc::planning
