#include "planning/generator.h"

#include <algorithm>
#include <random>
#include <string>

namespace conchrc::planning {

namespace {

NodeSpec MakeNode(std::string name, double cost = 0.0) {
  NodeSpec node;
  node.name = std::move(name);
  node.cost = cost;
  return node;
}

ArcSpec MakeArc(std::string name, std::vector<std::string> children, std::string parent,
                double cost) {
  ArcSpec arc;
  arc.name = std::move(name);
  arc.children = std::move(children);
  arc.parent = std::move(parent);
  arc.cost = cost;
  return arc;
}

}  // namespace

GraphSpec TableAssemblyGraph(int legs) {
  GraphSpec graph;
  graph.name = "Table" + std::to_string(legs);
  graph.root = "Table_FinalPose";
  graph.nodes.push_back(MakeNode("Plate_initPose"));
  graph.nodes.push_back(MakeNode("Plate_assemblyPose"));
  graph.nodes.push_back(MakeNode("Table_FinalPose"));
  for (int i = 1; i <= legs; ++i) {
    const std::string leg = "Leg" + std::to_string(i);
    graph.nodes.push_back(MakeNode(leg + "_T"));
    graph.nodes.push_back(MakeNode(leg + "_middlePose"));
    graph.nodes.push_back(MakeNode(leg + "_Plate_connected"));
  }
  graph.arcs.push_back(MakeArc("Plate_toAssembly", {"Plate_initPose"}, "Plate_assemblyPose", 1));
  for (int i = 1; i <= legs; ++i) {
    const std::string leg = "Leg" + std::to_string(i);
    const std::string previous =
        i == 1 ? "Plate_assemblyPose" : "Leg" + std::to_string(i - 1) + "_Plate_connected";
    graph.arcs.push_back(
        MakeArc(leg + "_toMiddle", {leg + "_T", previous}, leg + "_middlePose", 2));
    graph.arcs.push_back(
        MakeArc(leg + "_connect", {leg + "_T", previous}, leg + "_Plate_connected", 1));
    graph.arcs.push_back(
        MakeArc(leg + "_connectFromMiddle", {leg + "_middlePose"}, leg + "_Plate_connected", 1));
    graph.arcs.push_back(MakeArc(leg + "_connectFromMiddleHuman", {leg + "_middlePose"},
                                 leg + "_Plate_connected", 2));
    graph.arcs.push_back(
        MakeArc(leg + "_connectHuman", {leg + "_T", previous}, leg + "_Plate_connected", 5));
  }
  graph.arcs.push_back(MakeArc("Table_finish", {"Leg" + std::to_string(legs) + "_Plate_connected"},
                               "Table_FinalPose", 1));
  return graph;
}

ModelSpec TableAssembly(int legs) {
  ModelSpec spec;
  spec.name = "table" + std::to_string(legs);
  spec.graphs.push_back(TableAssemblyGraph(legs));
  return spec;
}

ModelSpec WideHierarchy(int width) {
  ModelSpec spec;
  spec.name = "wide" + std::to_string(width);
  GraphSpec cell;
  cell.name = "cell";
  cell.nodes = {MakeNode("in"), MakeNode("mid", 1), MakeNode("out")};
  cell.arcs.push_back(MakeArc("step", {"in"}, "mid", 1));
  cell.arcs.push_back(MakeArc("finish", {"mid"}, "out", 1));
  cell.arcs.push_back(MakeArc("shortcut", {"in"}, "out", 4));
  GraphSpec top;
  top.name = "wide";
  std::vector<std::string> level;
  for (int i = 1; i <= width; ++i) {
    const std::string s = "s" + std::to_string(i), t = "t" + std::to_string(i);
    top.nodes.push_back(MakeNode(s));
    top.nodes.push_back(MakeNode(t));
    ArcSpec arc = MakeArc("work" + std::to_string(i), {s}, t, 1);
    arc.lower = "cell";
    top.arcs.push_back(std::move(arc));
    level.push_back(t);
  }
  for (int depth = 1; level.size() > 1 || depth == 1; ++depth) {
    std::vector<std::string> next;
    for (std::size_t k = 0; k < level.size(); k += 2) {
      const std::string name = "j" + std::to_string(depth) + "_" + std::to_string(k / 2);
      top.nodes.push_back(MakeNode(name));
      std::vector<std::string> children{level[k]};
      if (k + 1 < level.size()) children.push_back(level[k + 1]);
      top.arcs.push_back(MakeArc("join" + name.substr(1), std::move(children), name, 0));
      next.push_back(name);
    }
    level = std::move(next);
  }
  top.root = level.front();
  spec.graphs.push_back(std::move(top));
  spec.graphs.push_back(std::move(cell));
  return spec;
}

ModelSpec DeepHierarchy(int depth, int chain) {
  ModelSpec spec;
  spec.name = "deep" + std::to_string(depth) + "x" + std::to_string(chain);
  for (int layer = 0; layer < depth; ++layer) {
    GraphSpec graph;
    graph.name = "layer" + std::to_string(layer);
    for (int i = 0; i < chain; ++i) graph.nodes.push_back(MakeNode("c" + std::to_string(i), 0));
    for (int i = 1; i < chain; ++i) {
      const std::string from = "c" + std::to_string(i - 1), to = "c" + std::to_string(i);
      ArcSpec arc = MakeArc("a" + std::to_string(i), {from}, to, 1);
      if (i == chain / 2 && layer + 1 < depth) {
        arc.lower = "layer" + std::to_string(layer + 1);
        graph.arcs.push_back(MakeArc("alt" + std::to_string(i), {from}, to,
                                     static_cast<double>(3 * (depth - layer) * chain)));
      }
      graph.arcs.push_back(std::move(arc));
    }
    spec.graphs.push_back(std::move(graph));
  }
  return spec;
}

namespace {

GraphSpec RandomGraph(const RandomGraphOptions& options, std::mt19937_64& rng,
                      const std::string& name, int nodes, ModelSpec* spec, int* lower_counter) {
  auto uniform = [&](int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(rng); };
  GraphSpec graph;
  graph.name = name;
  const int n = std::max(2, nodes);
  const int leaves = std::max(1, n / 3);
  for (int i = 0; i < n; ++i)
    graph.nodes.push_back(MakeNode("n" + std::to_string(i), uniform(0, options.max_cost)));
  std::vector<int> used(static_cast<std::size_t>(n), 0);
  std::vector<std::vector<int>> arcs_of(static_cast<std::size_t>(n));
  // bounded sharing: the distinct parents of each node so far (max_parents > 0)
  std::vector<int> parents(static_cast<std::size_t>(n), 0),
      last_parent(static_cast<std::size_t>(n), -1);
  const auto free_for = [&](int c, int i) {
    return options.max_parents <= 0 || last_parent[static_cast<std::size_t>(c)] == i ||
           parents[static_cast<std::size_t>(c)] < options.max_parents;
  };
  for (int i = leaves; i < n; ++i) {
    const int count = uniform(1, std::max(1, options.max_arcs_per_node));
    for (int k = 0; k < count; ++k) {
      const int lo = options.window > 0 ? std::max(0, i - options.window) : 0;
      std::vector<int> pool;
      for (int c = lo; c < i; ++c)
        if (free_for(c, i)) pool.push_back(c);
      if (pool.empty() && i + 1 == n) {
        for (int c = lo; c < i; ++c) pool.push_back(c);  // the root shares rather than be a leaf
      }
      if (pool.empty()) break;  // (bounded sharing) nothing free: i stays a leaf
      const int want =
          uniform(1, std::max(1, std::min(options.max_children, static_cast<int>(pool.size()))));
      std::shuffle(pool.begin(), pool.end(), rng);
      ArcSpec arc =
          MakeArc("h" + std::to_string(graph.arcs.size()), {},
                  graph.nodes[static_cast<std::size_t>(i)].name, uniform(0, options.max_cost));
      for (int c = 0; c < want; ++c) {
        const std::size_t child = static_cast<std::size_t>(pool[static_cast<std::size_t>(c)]);
        arc.children.push_back(graph.nodes[child].name);
        used[child] = 1;
        if (last_parent[child] != i) {
          last_parent[child] = i;
          ++parents[child];
        }
      }
      arcs_of[static_cast<std::size_t>(i)].push_back(static_cast<int>(graph.arcs.size()));
      graph.arcs.push_back(std::move(arc));
    }
  }
  // every node but the root is a child of some arc into a later node
  for (int v = 0; v + 1 < n; ++v) {
    if (used[static_cast<std::size_t>(v)]) continue;
    int u = uniform(std::max(v + 1, leaves), n - 1);
    while (arcs_of[static_cast<std::size_t>(u)].empty()) ++u;  // (bounded sharing: leaves)
    const std::vector<int>& choices = arcs_of[static_cast<std::size_t>(u)];
    ArcSpec& arc = graph.arcs[static_cast<std::size_t>(
        choices[static_cast<std::size_t>(uniform(0, static_cast<int>(choices.size()) - 1))])];
    arc.children.push_back(graph.nodes[static_cast<std::size_t>(v)].name);
    used[static_cast<std::size_t>(v)] = 1;
  }
  graph.root = graph.nodes.back().name;
  for (ArcSpec& arc : graph.arcs) {
    const int actions = options.max_actions > 0 ? uniform(0, options.max_actions) : 0;
    for (int k = 0; k < actions; ++k) {
      ActionSpec action;
      action.name = "act" + std::to_string(k);
      action.cost = uniform(0, options.max_cost);
      arc.actions.push_back(std::move(action));
    }
    if (arc.actions.empty() && arc.children.size() == 1 && options.lower_probability > 0 &&
        std::uniform_real_distribution<double>(0, 1)(rng) < options.lower_probability) {
      const std::string lower = "lower" + std::to_string((*lower_counter)++);
      RandomGraphOptions inner = options;
      inner.lower_probability = 0;
      inner.max_actions = 0;
      spec->graphs.push_back(
          RandomGraph(inner, rng, lower, options.lower_nodes, spec, lower_counter));
      arc.lower = lower;
    }
  }
  return graph;
}

}  // namespace

ModelSpec RandomModel(const RandomGraphOptions& options, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  ModelSpec spec;
  spec.name = "random" + std::to_string(seed);
  int lower_counter = 0;
  GraphSpec top = RandomGraph(options, rng, "g", options.nodes, &spec, &lower_counter);
  spec.graphs.insert(spec.graphs.begin(), std::move(top));
  return spec;
}

}  // namespace conchrc::planning
