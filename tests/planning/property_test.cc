// Property tests on random graphs: random feasible events, feasibility recounted from the
// definitions, incremental costs against costs from scratch, and the cost against brute-force
// enumeration of every cooperation path (solution graph).
#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>

#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/traversal.h"
#include "tests/planning/random_events.h"

namespace conchrc::planning {
namespace {

// ---- feasibility straight from the paper's definitions (independent of the engine's counters)
bool Cond1(const Engine& e, ArcId a);
bool GraphActive(const Engine& e, GraphId g) {
  const Graph& graph = e.model().graph(g);
  return graph.refines == kNone || Cond1(e, graph.refines);
}
bool Cond1(const Engine& e, ArcId a) {
  const Arc& arc = e.model().arc(a);
  for (NodeId c : arc.children)
    if (!e.met(c)) return false;
  return !e.solved(a) && !e.disabled(a) && GraphActive(e, arc.graph);
}
bool NodeFeasibleRef(const Engine& e, NodeId n) {
  const Node& node = e.model().node(n);
  if (!GraphActive(e, node.graph) || e.met(n)) return false;
  if (node.leaf) return node.mirror_of == kNone;
  return std::any_of(node.in_arcs.begin(), node.in_arcs.end(),
                     [&](ArcId a) { return e.solved(a); });
}
bool ArcFeasibleRef(const Engine& e, ArcId a);
bool GraphFeasibleRef(const Engine& e, GraphId g) {
  const Graph& graph = e.model().graph(g);
  for (NodeId n = graph.first_node; n < graph.end_node; ++n)
    if (NodeFeasibleRef(e, n)) return true;
  for (ArcId a = graph.first_arc; a < graph.end_arc; ++a)
    if (ArcFeasibleRef(e, a)) return true;
  return false;
}
bool ArcFeasibleRef(const Engine& e, ArcId a) {
  const Arc& arc = e.model().arc(a);
  return Cond1(e, a) && (arc.lower == kNone || GraphFeasibleRef(e, arc.lower));
}

// ---- brute-force enumeration of cooperation paths (single-layer graphs)
struct Enumeration {
  long paths = 0;
  double min_tree = kInfinity;      // unfolded (per-use) cost: what the engine's R computes
  double min_distinct = kInfinity;  // distinct nodes and arcs counted once
  bool any_sharing = false;         // some path needs one unmet node twice
};

Enumeration Enumerate(const Engine& e) {
  const Model& m = e.model();
  Enumeration out;
  std::map<NodeId, ArcId> choice;
  const NodeId root = m.graph(m.top()).root;
  // terminal: met, leaf, or fed by a solved arc
  auto terminal = [&](NodeId n) {
    return e.met(n) || m.node(n).leaf ||
           std::any_of(m.node(n).in_arcs.begin(), m.node(n).in_arcs.end(),
                       [&](ArcId a) { return e.solved(a); });
  };
  std::function<double(NodeId, std::map<NodeId, int>&)> unfold = [&](NodeId n,
                                                                     std::map<NodeId, int>& uses) {
    if (e.met(n)) return 0.0;
    ++uses[n];
    double cost = m.node(n).cost;
    if (terminal(n)) return cost;
    const ArcId a = choice.at(n);
    cost += e.RemainingArcCost(a);
    for (NodeId c : m.arc(a).children) cost += unfold(c, uses);
    return cost;
  };
  std::function<void(std::vector<NodeId>)> expand = [&](std::vector<NodeId> open) {
    while (!open.empty() && (terminal(open.back()) || choice.contains(open.back())))
      open.pop_back();
    if (open.empty()) {
      ++out.paths;
      std::map<NodeId, int> uses;
      const double tree = unfold(root, uses);
      std::set<ArcId> arcs;
      double distinct = 0;
      for (const auto& [n, count] : uses) {
        distinct += m.node(n).cost;
        if (count > 1) out.any_sharing = true;
        if (!terminal(n)) arcs.insert(choice.at(n));
      }
      for (ArcId a : arcs) distinct += e.RemainingArcCost(a);
      out.min_tree = std::min(out.min_tree, tree);
      out.min_distinct = std::min(out.min_distinct, distinct);
      return;
    }
    const NodeId n = open.back();
    open.pop_back();
    for (ArcId a : m.node(n).in_arcs) {
      if (e.disabled(a)) continue;
      choice[n] = a;
      std::vector<NodeId> next = open;
      for (NodeId c : m.arc(a).children) next.push_back(c);
      expand(next);
      choice.erase(n);
    }
  };
  expand({root});
  return out;
}

void CheckInvariants(const Engine& e, bool enumerate) {
  const Model& m = e.model();
  std::int64_t feasible = 0;
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n) {
    ASSERT_EQ(e.feasible(n), NodeFeasibleRef(e, n)) << m.QualifiedName(n);
    feasible += e.feasible(n) ? 1 : 0;
  }
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs().size()); ++a) {
    ASSERT_EQ(e.arc_feasible(a), ArcFeasibleRef(e, a)) << m.QualifiedArcName(a);
    feasible += e.arc_feasible(a) ? 1 : 0;
  }
  ASSERT_EQ(e.feasible_count(), feasible);
  ASSERT_EQ(e.failed(), feasible == 0 && !e.solved());
  // incremental costs are bit-identical to costs from scratch
  const std::vector<double> scratch = e.CostsFromScratch();
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n)
    ASSERT_EQ(e.remaining_cost(n), scratch[static_cast<std::size_t>(n)]) << m.QualifiedName(n);
  if (e.remaining_cost() != kInfinity) {
    ASSERT_FALSE(e.failed());
  }
  if (enumerate) {
    const Enumeration paths = Enumerate(e);
    ASSERT_EQ(paths.paths > 0, e.remaining_cost() != kInfinity);
    ASSERT_EQ(paths.min_tree, e.remaining_cost());
    ASSERT_LE(paths.min_distinct, e.remaining_cost());
    if (!paths.any_sharing) {
      ASSERT_EQ(paths.min_distinct, e.remaining_cost());
    }
    const PathSummary selected = SelectedPath(e, m.top());
    ASSERT_GE(selected.cost, paths.min_distinct);
    ASSERT_LE(selected.cost, e.remaining_cost());
  }
}

void Play(const ModelSpec& spec, std::uint64_t seed, bool enumerate, bool meet_parent) {
  Engine e(std::make_shared<const Model>(BuildModel(spec)), EngineOptions{meet_parent});
  std::mt19937_64 rng(seed);
  CheckInvariants(e, enumerate);
  bool dead = e.remaining_cost() == kInfinity;
  for (int step = 0; step < 500 && !e.solved(); ++step) {
    const std::vector<Candidate> candidates = Candidates(e);
    if (candidates.empty()) break;
    const Candidate c =
        candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)];
    const EventResult result = Apply(e, c);
    ASSERT_TRUE(result.ok()) << result.message;
    CheckInvariants(e, enumerate);
    if (dead) {
      ASSERT_EQ(e.remaining_cost(), kInfinity);  // a lost path never comes back
    }
    dead = e.remaining_cost() == kInfinity;
  }
  // the end: root met, or failure exactly when no path remains
  if (e.solved()) {
    EXPECT_FALSE(e.failed());
  } else {
    EXPECT_TRUE(e.failed());
    EXPECT_EQ(e.remaining_cost(), kInfinity);
  }
}

TEST(Property, RandomSingleLayerGraphsAgainstBruteForce) {
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    RandomGraphOptions options;
    options.nodes = 4 + static_cast<int>(seed % 6);
    options.max_actions = seed % 3 == 0 ? 2 : 0;
    SCOPED_TRACE("seed " + std::to_string(seed));
    Play(RandomModel(options, seed), seed * 7 + 1, true, seed % 2 == 0);
    if (HasFatalFailure()) return;
  }
}

TEST(Property, RandomHierarchicalGraphs) {
  for (std::uint64_t seed = 0; seed < 150; ++seed) {
    RandomGraphOptions options;
    options.nodes = 5 + static_cast<int>(seed % 8);
    options.lower_probability = 0.5;
    options.lower_nodes = 3 + static_cast<int>(seed % 3);
    SCOPED_TRACE("seed " + std::to_string(seed));
    Play(RandomModel(options, 1000 + seed), seed, false, seed % 2 == 1);
    if (HasFatalFailure()) return;
  }
}

TEST(Property, LargerRandomGraphsIncrementalEqualsScratch) {
  for (std::uint64_t seed = 0; seed < 6; ++seed) {
    RandomGraphOptions options;
    options.nodes = 300;
    options.window = 20;
    options.max_actions = 1;
    options.lower_probability = 0.1;
    Play(RandomModel(options, 5000 + seed), seed, false, true);
    if (HasFatalFailure()) return;
  }
}

TEST(Property, TableAssemblyPathCountAndCostAgainstEnumeration) {
  for (int legs = 1; legs <= 5; ++legs) {
    Engine e(std::make_shared<const Model>(BuildModel(TableAssembly(legs))));
    const Enumeration paths = Enumerate(e);
    long expected = 1;
    for (int i = 0; i < legs; ++i) expected *= 4;
    EXPECT_EQ(paths.paths, expected);
    EXPECT_FALSE(paths.any_sharing);  // many arcs share nodes, but no path needs one twice
    EXPECT_EQ(paths.min_distinct, legs + 2.0);
    EXPECT_EQ(e.remaining_cost(), legs + 2.0);
  }
}

TEST(Property, AndSharingIsCountedPerUseAndDocumentedAsAnUpperBound) {
  // {a} -> b (1), {a, b} -> c (1), with leaf a costing 5: R counts a once per use (12, see
  // engine.h); the distinct-element cost of the same path is 7.
  ModelSpec spec;
  spec.name = "share";
  GraphSpec g;
  g.name = "g";
  g.nodes = {NodeSpec{"a", 5, {}, {}, {}, InstanceRef::kSame, false, {}},
             NodeSpec{"b", 0, {}, {}, {}, InstanceRef::kSame, false, {}},
             NodeSpec{"c", 0, {}, {}, {}, InstanceRef::kSame, false, {}}};
  ArcSpec h1;
  h1.name = "h1";
  h1.children = {"a"};
  h1.parent = "b";
  h1.cost = 1;
  ArcSpec h2;
  h2.name = "h2";
  h2.children = {"a", "b"};
  h2.parent = "c";
  h2.cost = 1;
  g.arcs = {h1, h2};
  spec.graphs.push_back(g);
  Engine e(std::make_shared<const Model>(BuildModel(spec)));
  EXPECT_EQ(e.remaining_cost(), 12.0);  // 1 + 5 + (1 + 5)
  EXPECT_EQ(SelectedPath(e, e.model().top()).cost, 7.0);
  const Enumeration paths = Enumerate(e);
  EXPECT_TRUE(paths.any_sharing);
  EXPECT_EQ(paths.min_tree, 12.0);
  EXPECT_EQ(paths.min_distinct, 7.0);
  ASSERT_TRUE(e.MeetNode("a").ok());  // once a is met it costs nothing: R is exact again
  EXPECT_EQ(e.remaining_cost(), 2.0);
}

}  // namespace
}  // namespace conchrc::planning
