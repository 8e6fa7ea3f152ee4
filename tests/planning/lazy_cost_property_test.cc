// Property tests of the lazy costs (EngineOptions::lazy_costs, the default; cost_forest.h) on
// random and generated graphs: an eager and a lazy engine take the same random events and, after
// each, agree with the costs from scratch exactly.
#include <gtest/gtest.h>

#include <functional>
#include <memory>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "planning/cost_forest.h"
#include "planning/engine.h"
#include "planning/generator.h"
#include "planning/traversal.h"
#include "tests/planning/random_events.h"

namespace conchrc::planning {
namespace {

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
      const EventResult result = Apply(*e, c);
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

}  // namespace
}  // namespace conchrc::planning
