// Property tests on random graphs: random feasible events, feasibility recounted from the
// definitions, incremental costs against costs from scratch, and the cost against brute-force
// enumeration of every cooperation path (solution graph).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <random>
#include <set>
#include <string>
#include <tuple>

#include "planning/cost_forest.h"
#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/traversal.h"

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

// All events possible now: feasible non-mirror nodes, feasible arcs, ready actions.
struct Candidate {
  int kind;  // 0 meet, 1 solve, 2 action
  std::int32_t id;
};
std::vector<Candidate> Candidates(const Engine& e) {
  const Model& m = e.model();
  std::vector<Candidate> out;
  for (NodeId n = 0; n < static_cast<NodeId>(m.nodes().size()); ++n)
    if (e.feasible(n)) out.push_back({0, n});
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs().size()); ++a) {
    if (!e.arc_feasible(a)) continue;
    out.push_back({1, a});
    const Arc& arc = m.arc(a);
    for (ActionId i = arc.first_action; i < arc.first_action + arc.action_count; ++i) {
      bool ready = !e.done(i);
      for (int p : m.action(i).predecessors) ready = ready && e.done(arc.first_action + p);
      if (ready) out.push_back({2, i});
    }
  }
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
    EventResult result;
    if (c.kind == 0) result = e.MeetNode(c.id);
    if (c.kind == 1) result = e.SolveArc(c.id);
    if (c.kind == 2) {
      const Action& action = e.model().action(c.id);
      result = e.DoAction(c.id, action.agents.empty() ? kNone : action.agents.front());
    }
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

// ---- lazy costs (EngineOptions::lazy_costs, the default; cost_forest.h): the same random events
// applied to an eager and a lazy engine; after each, both engines' costs equal the costs from
// scratch exactly (integer units of 1e-6, cost_units.h, whatever the costs' decimals), and both
// agree on every best arc and suggestion. A cost hook, when given, answers with arbitrary doubles
// (rounded to units on entry, as a simulator's predictions are).
// `start`, when given, is applied to both engines first (events taken as they come).
void PlayLazy(const ModelSpec& spec, std::uint64_t seed, bool meet_parent, int steps = 400,
              ActionCostFn hook = nullptr, std::function<void(Engine&)> start = nullptr) {
  const auto model = std::make_shared<const Model>(BuildModel(spec));
  Engine eager(model, EngineOptions{meet_parent, false});
  Engine lazy(model, EngineOptions{meet_parent, true});
  if (hook) {
    eager.SetActionCostFn(hook);
    lazy.SetActionCostFn(hook);
  }
  if (start) {
    start(eager);
    start(lazy);
  }
  std::mt19937_64 rng(seed);
  auto check = [&]() {
    const std::vector<double> scratch = lazy.CostsFromScratch();
    for (NodeId n = 0; n < static_cast<NodeId>(model->nodes().size()); ++n) {
      ASSERT_EQ(lazy.remaining_cost(n), scratch[static_cast<std::size_t>(n)])
          << model->QualifiedName(n);
      ASSERT_EQ(eager.remaining_cost(n), scratch[static_cast<std::size_t>(n)])
          << model->QualifiedName(n);
      ASSERT_EQ(lazy.remaining_units(n), eager.remaining_units(n)) << model->QualifiedName(n);
      ASSERT_EQ(lazy.best_arc(n), eager.best_arc(n)) << model->QualifiedName(n);
    }
    ASSERT_EQ(lazy.remaining_cost(), eager.remaining_cost());
    const std::vector<Step> a = SuggestUpTo(lazy, 16), b = SuggestUpTo(eager, 16);
    ASSERT_EQ(a.size(), b.size());
    for (std::size_t i = 0; i < a.size(); ++i)
      ASSERT_EQ(Describe(lazy.model(), a[i]), Describe(eager.model(), b[i]));
  };
  check();
  for (int step = 0; step < steps && !lazy.solved(); ++step) {
    const std::vector<Candidate> candidates = Candidates(lazy);
    if (candidates.empty()) break;
    const Candidate c =
        candidates[std::uniform_int_distribution<std::size_t>(0, candidates.size() - 1)(rng)];
    for (Engine* e : {&eager, &lazy}) {
      EventResult result;
      if (c.kind == 0) result = e->MeetNode(c.id);
      if (c.kind == 1) result = e->SolveArc(c.id);
      if (c.kind == 2) {
        const Action& action = model->action(c.id);
        result = e->DoAction(c.id, action.agents.empty() ? kNone : action.agents.front());
      }
      ASSERT_TRUE(result.ok()) << result.message;
    }
    check();
    if (::testing::Test::HasFatalFailure()) return;
  }
}

TEST(Property, LazyCostsOnRandomHierarchicalGraphs) {
  for (std::uint64_t seed = 0; seed < 120; ++seed) {
    RandomGraphOptions options;
    options.nodes = 5 + static_cast<int>(seed % 20);
    options.lower_probability = seed % 3 == 0 ? 0.0 : 0.4;
    options.lower_nodes = 3 + static_cast<int>(seed % 4);
    options.max_actions = seed % 4 == 0 ? 2 : 0;
    SCOPED_TRACE("seed " + std::to_string(seed));
    PlayLazy(RandomModel(options, 9000 + seed), seed, seed % 2 == 0);
    if (HasFatalFailure()) return;
  }
}

TEST(Property, LazyCostsOnDeepRandomChains) {
  // every node hangs on one of the previous two (window 2, one child per arc): a chain hundreds of
  // nodes deep with OR alternatives (1-3 arcs per node), actions, and random lower graphs along
  // it; then shorter chains with AND-sharing (two children from the previous three: the per-use
  // costs grow geometrically, so the chains stay short enough for exact sums below 2^53)
  for (std::uint64_t seed = 0; seed < 16; ++seed) {
    RandomGraphOptions options;
    const bool sharing = seed >= 10;
    options.nodes = sharing ? 30 + static_cast<int>(seed) : 150 + static_cast<int>(seed * 20);
    options.window = sharing ? 3 : 2;
    options.max_children = sharing ? 2 : 1;
    options.max_arcs_per_node = 1 + static_cast<int>(seed % 3);
    options.lower_probability = seed % 2 == 0 ? 0.2 : 0.0;
    options.max_actions = 1;
    SCOPED_TRACE("seed " + std::to_string(seed));
    PlayLazy(RandomModel(options, 7000 + seed), seed, seed % 3 == 0, 600);
    if (HasFatalFailure()) return;
  }
}

// Every cost c of a generated spec becomes the decimal (10 c + 7) / 100 (0.07, 0.17, ...): none
// is a binary fraction, so sums of doubles in another order would round differently.
ModelSpec WithDecimalCosts(ModelSpec spec) {
  const auto decimal = [](double c) { return (10.0 * c + 7.0) / 100.0; };
  for (GraphSpec& graph : spec.graphs) {
    for (NodeSpec& node : graph.nodes) node.cost = decimal(node.cost);
    for (ArcSpec& arc : graph.arcs) {
      arc.cost = decimal(arc.cost);
      for (ActionSpec& action : arc.actions) {
        action.cost = decimal(action.cost);
        for (auto& [agent, cost] : action.agent_costs) cost = decimal(cost);
      }
    }
  }
  return spec;
}

TEST(Property, LazyCostsAreExactWithDecimalCostsAndAHooksArbitraryDoubles) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    RandomGraphOptions options;
    options.nodes = seed < 20 ? 8 + static_cast<int>(seed) : 200 + static_cast<int>(seed * 5);
    options.window = seed < 20 ? 0 : 2;
    options.max_children = seed < 20 ? 3 : 1;
    options.lower_probability = seed % 3 == 0 ? 0.0 : 0.3;
    options.max_actions = 2;
    SCOPED_TRACE("seed " + std::to_string(seed));
    ActionCostFn hook;
    if (seed % 2 == 1) {
      hook = [](const Model&, ActionId action, AgentId) -> std::optional<double> {
        return std::sqrt(2.0 + action) / 3.0;  // irrational: rounded to 1e-6 on entry
      };
    }
    PlayLazy(WithDecimalCosts(RandomModel(options, 11000 + seed)), seed, seed % 4 == 0, 400, hook);
    if (HasFatalFailure()) return;
  }
  PlayLazy(WithDecimalCosts(TableAssembly(40)), 1, true);
  PlayLazy(WithDecimalCosts(DeepHierarchy(30, 4)), 2, false);
}

TEST(Property, LazyCostsOnGeneratedShapes) {
  PlayLazy(TableAssembly(12), 1, true);
  PlayLazy(TableAssembly(12), 2, false);
  PlayLazy(WideHierarchy(20), 3, true);
  PlayLazy(DeepHierarchy(8, 5), 4, true);
  PlayLazy(DeepHierarchy(8, 5), 5, false);
  ModelSpec additive = DeepHierarchy(6, 4);
  additive.refined_arc_cost = RefinedArcCost::kAdditive;
  PlayLazy(additive, 6, true);
}

// Deep chains with a flat alternative at every layer: layer l is a chain c0 .. c{n-1} (random node
// and arc costs, some arcs with an action, some nodes with a second alternative from two back,
// alone or with the node between); one arc of each layer but the last is refined by the next
// layer beside a flat alternative whose cost is drawn across the lower layers' cost, so that
// events make the cheapest switch from the lower graph to the flat arc and back.
ModelSpec DeepChainsWithFlatAlternatives(std::uint64_t seed, int layers, int chain) {
  std::mt19937_64 rng(seed);
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  auto arc = [](std::string name, std::vector<std::string> children, std::string to, int cost) {
    ArcSpec a;
    std::tie(a.name, a.children, a.parent) = std::tie(name, children, to);
    a.cost = cost;
    return a;
  };
  ModelSpec spec;
  spec.name = "deep_flat" + std::to_string(seed);
  for (int layer = 0; layer < layers; ++layer) {
    GraphSpec graph;
    graph.name = "layer" + std::to_string(layer);
    for (int i = 0; i < chain; ++i) {
      NodeSpec node;
      node.name = "c" + std::to_string(i);
      node.cost = uniform(0, 2);
      graph.nodes.push_back(std::move(node));
    }
    graph.root = graph.nodes.back().name;
    const int refined = uniform(1, chain - 1);
    for (int i = 1; i < chain; ++i) {
      const std::string from = "c" + std::to_string(i - 1), to = "c" + std::to_string(i);
      ArcSpec a = arc("a" + std::to_string(i), {from}, to, uniform(0, 4));
      const bool lower = i == refined && layer + 1 < layers;
      if (lower) {
        a.lower = "layer" + std::to_string(layer + 1);
      } else if (uniform(0, 2) == 0) {
        ActionSpec action;
        action.name = "act";
        action.cost = uniform(0, 3);
        a.actions.push_back(std::move(action));
      }
      graph.arcs.push_back(std::move(a));
      if (lower) {
        graph.arcs.push_back(
            arc("flat" + std::to_string(i), {from}, to, uniform(0, 4 * chain * (layers - layer))));
      }
      if (i >= 2 && uniform(0, 3) == 0) {
        std::vector<std::string> children{"c" + std::to_string(i - 2)};
        if (uniform(0, 1) == 0) children.push_back(from);
        graph.arcs.push_back(arc("b" + std::to_string(i), std::move(children), to, uniform(0, 8)));
      }
    }
    spec.graphs.push_back(std::move(graph));
  }
  return spec;
}

TEST(Property, LazyCostsOnDeepChainsWithFlatAlternativesAtEveryLayer) {
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    const int layers = 3 + static_cast<int>(seed % 12), chain = 3 + static_cast<int>(seed % 7);
    ModelSpec spec = DeepChainsWithFlatAlternatives(seed, layers, chain);
    if (seed % 5 == 4) spec.refined_arc_cost = RefinedArcCost::kAdditive;
    SCOPED_TRACE("seed " + std::to_string(seed));
    PlayLazy(spec, seed, seed % 2 == 0, 600);
    if (HasFatalFailure()) return;
  }
}

// The benchmark's deep run (BM_DeepEvent): every layer but the last advanced to its refined arc,
// then random events, mostly in the bottom layer, with every layer above attached to it.
TEST(Property, LazyCostsWithEventsAtTheBottomOfADeepHierarchy) {
  for (int layers : {6, 20}) {
    const int chain = 6;
    auto drive = [&](Engine& e) {
      ASSERT_TRUE(e.MeetNode("layer0/c0").ok());
      for (int layer = 0; layer + 1 < layers; ++layer) {
        const std::string graph = "layer" + std::to_string(layer) + "/";
        for (int i = 1; i < chain / 2; ++i) {
          ASSERT_TRUE(e.SolveArc(graph + "a" + std::to_string(i)).ok());
          const NodeId reached = e.model().FindNode(graph + "c" + std::to_string(i));
          if (!e.met(reached)) {
            ASSERT_TRUE(e.MeetNode(reached).ok());
          }
        }
      }
    };
    for (std::uint64_t seed = 0; seed < 6; ++seed) {
      SCOPED_TRACE("layers " + std::to_string(layers) + " seed " + std::to_string(seed));
      PlayLazy(DeepHierarchy(layers, chain), seed, seed % 2 == 0, 200, nullptr, drive);
      if (HasFatalFailure()) return;
    }
  }
  // the refined arc's parent of every layer but the last hangs on the lower root, with slack
  const auto model = std::make_shared<const Model>(BuildModel(DeepHierarchy(30, 10)));
  const CostForest forest(*model);
  for (int layer = 0; layer + 1 < 30; ++layer) {
    const NodeId parent = model->FindNode("layer" + std::to_string(layer) + "/c5");
    const NodeId lower = model->FindNode("layer" + std::to_string(layer + 1) + "/c9");
    EXPECT_EQ(forest.parent(parent), lower) << layer;
    EXPECT_TRUE(forest.slack(parent)) << layer;
    EXPECT_FALSE(forest.overflow(lower)) << layer;
  }
  EXPECT_EQ(forest.partial(), 29u);
}

TEST(Property, LazyCostsShiftLongChainsWithoutRecomputingThem) {
  // the table's stages each hang on the previous stage in every alternative: all attached
  const auto model = std::make_shared<const Model>(BuildModel(TableAssembly(50)));
  const CostForest forest(*model);
  std::size_t stages = 0;
  for (NodeId n = 0; n < static_cast<NodeId>(model->nodes().size()); ++n) {
    const std::string_view name = model->node(n).name;
    if (name.find("_Plate_connected") == std::string_view::npos) continue;
    ++stages;
    EXPECT_NE(forest.parent(n), kNone) << name;
    EXPECT_FALSE(forest.overflow(n)) << name;
    EXPECT_LE(forest.notify(n).size(), 2u) << name;
  }
  EXPECT_EQ(stages, 50u);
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
