// NameLookups (planning/name_lookups.h): the hashes come out in the validation's lookup order.
#include "planning/name_lookups.h"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace conchrc::planning::internal {
namespace {

ArcSpec Arc(const std::string& name, const std::string& parent,
            const std::vector<std::string>& children) {
  ArcSpec arc;
  arc.name = name;
  arc.parent = parent;
  arc.children = children;
  return arc;
}

// A chain of `count` nodes n0..n{count-1}, an arc per node but the last, each with two children
// (the next node and the last one): more lookups than NameLookups keeps ahead.
GraphSpec Chain(int count) {
  GraphSpec graph;
  graph.name = "chain";
  for (int i = 0; i < count; ++i) {
    NodeSpec node;
    node.name = std::to_string(i).append("n");
    graph.nodes.push_back(node);
  }
  for (int i = 0; i + 1 < count; ++i) {
    graph.arcs.push_back(Arc(std::to_string(i).append("a"), graph.nodes[i].name,
                             {graph.nodes[i + 1].name, graph.nodes.back().name}));
  }
  return graph;
}

TEST(NameLookups, NodePassHashesEveryNodeNameInOrder) {
  for (int count : {1, 3, 40}) {
    const GraphSpec graph = Chain(count);
    NameIndex nodes, arcs;
    NameLookups lookups(graph, nodes, arcs, false);
    for (const NodeSpec& node : graph.nodes)
      EXPECT_EQ(lookups.Next(), NameIndex::Hash(node.name)) << count << " " << node.name;
  }
}

TEST(NameLookups, ArcPassHashesNameParentAndChildrenOfEachArcInOrder) {
  for (int count : {2, 5, 40}) {
    const GraphSpec graph = Chain(count);
    // the node index filled as the validation has it in its arc pass (prefetches read it)
    NameIndex nodes, arcs;
    const auto node_name = [&](std::int32_t v) -> const std::string& {
      return graph.nodes[static_cast<std::size_t>(v)].name;
    };
    for (std::size_t i = 0; i < graph.nodes.size(); ++i)
      nodes.Emplace(graph.nodes[i].name, static_cast<std::int32_t>(i), node_name);
    NameLookups lookups(graph, nodes, arcs, true);
    for (const ArcSpec& arc : graph.arcs) {
      EXPECT_EQ(lookups.Next(), NameIndex::Hash(arc.name)) << arc.name;
      EXPECT_EQ(lookups.Next(), NameIndex::Hash(arc.parent)) << arc.name;
      for (const std::string& child : arc.children)
        EXPECT_EQ(lookups.Next(), NameIndex::Hash(child)) << arc.name << " " << child;
    }
  }
}

TEST(NameLookups, AnArcWithoutChildrenHasOnlyItsNameAndParent) {
  GraphSpec graph = Chain(3);
  graph.arcs.insert(graph.arcs.begin(), Arc("empty", "0n", {}));
  NameIndex nodes, arcs;
  NameLookups lookups(graph, nodes, arcs, true);
  EXPECT_EQ(lookups.Next(), NameIndex::Hash("empty"));
  EXPECT_EQ(lookups.Next(), NameIndex::Hash("0n"));
  EXPECT_EQ(lookups.Next(), NameIndex::Hash("0a"));  // the next arc's name
}

}  // namespace
}  // namespace conchrc::planning::internal
