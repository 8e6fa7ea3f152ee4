// Model building and validation from specs (the formats feed the same builder).
#include "planning/model.h"

#include <gtest/gtest.h>

#include <string>

#include "planning/yaml_format.h"

namespace conchrc::planning {
namespace {

std::string ErrorOf(const std::string& yaml) {
  try {
    (void)BuildModel(ParseYamlSpec(yaml, "m.yaml"));
  } catch (const GraphError& error) {
    return error.what();
  }
  return "";
}

TEST(Model, DenseIdsAndAdjacency) {
  const Model model = BuildModel(ParseYamlSpec(R"(
conchrc_graph: 1
name: m
graphs:
  - name: g
    nodes: [a, b, c]
    arcs:
      - {name: h1, children: [a], parent: b}
      - {name: h2, children: [a, b], parent: c}
)",
                                               "m.yaml"));
  const NodeId a = model.FindNode("a"), b = model.FindNode("g/b"), c = model.FindNode("c");
  EXPECT_TRUE(model.node(a).leaf);
  EXPECT_EQ(model.node(a).out_arcs.size(), 2u);
  EXPECT_EQ(model.node(c).in_arcs.size(), 1u);
  EXPECT_EQ(model.graph(model.top()).root, c);
  EXPECT_LT(model.rank(a), model.rank(b));
  EXPECT_LT(model.rank(b), model.rank(c));
  EXPECT_EQ(model.QualifiedName(b), "g/b");
  EXPECT_EQ(model.FindNode("nope"), kNone);
}

TEST(Model, AmbiguousShortNamesNeedTheGraph) {
  const Model model = BuildModel(ParseYamlSpec(R"(
conchrc_graph: 1
name: m
graphs:
  - {name: a, nodes: [s, t], arcs: [{name: h, children: [s], parent: t}]}
  - {name: b, nodes: [s, t], arcs: [{name: h, children: [s], parent: t}]}
)",
                                               "m.yaml"));
  bool ambiguous = false;
  EXPECT_EQ(model.FindNode("s", &ambiguous), kNone);
  EXPECT_TRUE(ambiguous);
  EXPECT_NE(model.FindNode("a/s", &ambiguous), kNone);
  EXPECT_FALSE(ambiguous);
}

TEST(Model, ValidationMessages) {
  const std::string head = "conchrc_graph: 1\nname: m\n";
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a], "
                           "parent: b}]}\n  - {name: g, nodes: [a]}\n")
                .find("duplicate graph 'g'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b, c], arcs: [{name: h, children: "
                           "[a], parent: b}, {name: k, children: [b], parent: c}]}\n"
                           "  - {name: f, nodes: [{name: x, entangled: g/a}, y, z], arcs: [{name: "
                           "h, children: [y], parent: x}, {name: k, children: [x], parent: z}]}\n")
                .find("is entangled but is not a leaf"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - name: g\n    nodes: [a, b]\n    arcs:\n      - name: h\n"
                           "        children: [a]\n        parent: b\n        actions:\n"
                           "          - {name: x, after: [y]}\n          - {name: y, after: [x]}\n")
                .find("precedence has a cycle"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a], "
                           "parent: b, lower: l, map: {children: {a: nothere}}}]}\n"
                           "  - {name: l, nodes: [p, q], arcs: [{name: k, children: [p], parent: "
                           "q}]}\n")
                .find("not a leaf of lower graph 'l'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a], "
                           "parent: b, lower: l, map: {parent: p}}]}\n"
                           "  - {name: l, nodes: [p, q], arcs: [{name: k, children: [p], parent: "
                           "q}]}\n")
                .find("but the root of 'l' is 'q'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a], "
                           "parent: b, lower: g}]}\n")
                .find("cycle of lower layers"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a], "
                           "parent: b, lower: nope}]}\n")
                .find("unknown lower-layer graph 'nope'"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: [a, b], arcs: [{name: h, children: [a, "
                           "a], parent: b}]}\n")
                .find("lists child 'a' twice"),
            std::string::npos);
  EXPECT_NE(ErrorOf(head + "graphs:\n  - {name: g, nodes: ['a/b', c]}\n").find("must not contain"),
            std::string::npos);
}

}  // namespace
}  // namespace conchrc::planning
