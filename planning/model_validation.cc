#include "planning/model_validation.h"

#include <algorithm>
#include <string_view>
#include <unordered_set>
#include <utility>

namespace conchrc::planning::internal {
namespace {

bool IsLeaf(const GraphSpec& graph, const std::string& name) {
  return std::none_of(graph.arcs.begin(), graph.arcs.end(),
                      [&](const ArcSpec& a) { return a.parent == name; });
}

const GraphSpec& Named(const SpecIndex& specs, const SourceLocation& where,
                       const std::string& name) {
  const GraphSpec* found = FindSpec(specs, name);
  if (found == nullptr) throw GraphError(where, "unknown graph '" + name + "'");
  return *found;
}

}  // namespace

ValidatedSpecs ValidateModelSpec(const ModelSpec& spec, const SpecIndex& specs,
                                 std::vector<std::string>* warnings, ScratchArena* scratch) {
  ValidatedSpecs result;
  std::unordered_set<std::string> names;
  for (const AgentSpec& agent : spec.agents) {
    CheckName(agent.name, "agent", agent.where);
    if (!names.insert(agent.name).second)
      throw GraphError(agent.where, "duplicate agent '" + agent.name + "'");
  }
  names.clear();
  for (const GraphSpec& graph : spec.graphs) {
    if (!names.insert(graph.name).second)
      throw GraphError(graph.where, "duplicate graph '" + graph.name + "'");
  }
  if (!spec.termination.empty() && FindSpec(specs, spec.termination) == nullptr) {
    throw GraphError(spec.where, "unknown termination graph '" + spec.termination + "'");
  }
  // (the name indices are kept for the graph with the most nodes and the one with the most arcs)
  ResolvedArcs* most_nodes = nullptr;
  ResolvedArcs* most_arcs = nullptr;
  for (const GraphSpec& graph : spec.graphs) {
    ResolvedArcs& resolved = result.resolved[&graph];
    result.roots[graph.name] = ValidateGraphSpec(spec, specs, graph, warnings, &resolved, scratch);
    if (most_nodes == nullptr || resolved.nodes.size() > most_nodes->nodes.size()) {
      if (most_nodes != nullptr) most_nodes->nodes = NameIndex();
      most_nodes = &resolved;
    } else {
      resolved.nodes = NameIndex();
    }
    if (most_arcs == nullptr || resolved.arcs.size() > most_arcs->arcs.size()) {
      if (most_arcs != nullptr) most_arcs->arcs = NameIndex();
      most_arcs = &resolved;
    } else {
      resolved.arcs = NameIndex();
    }
  }
  // Refinement cycles: a graph refining itself through lower layers.
  // (iterative depth-first search: lower graphs may nest thousands of layers deep)
  std::unordered_map<std::string_view, int> colour;
  std::vector<std::pair<const GraphSpec*, std::size_t>> stack;  // (graph, next arc)
  for (const GraphSpec& start : spec.graphs) {
    if (colour[start.name] != 0) continue;
    colour[start.name] = 1;
    stack.emplace_back(&start, 0);
    while (!stack.empty()) {
      auto& [graph, next] = stack.back();
      if (next == graph->arcs.size()) {
        colour[graph->name] = 2;
        stack.pop_back();
        continue;
      }
      const ArcSpec& arc = graph->arcs[next++];
      if (arc.lower.empty()) continue;
      int& state = colour[arc.lower];
      if (state == 1) {
        throw GraphError(arc.where, "cycle of lower layers: hyper-arc '" + arc.name +
                                        "' of graph '" + graph->name + "' is refined by graph '" +
                                        arc.lower + "', which contains it");
      }
      if (state == 0) {
        state = 1;
        stack.emplace_back(&Named(specs, arc.where, arc.lower), 0);
      }
    }
  }
  // Lower mappings and entanglement targets (by name).
  for (const GraphSpec& graph : spec.graphs) {
    for (const ArcSpec& arc : graph.arcs) {
      if (arc.lower.empty()) continue;
      const GraphSpec& lower = Named(specs, arc.where, arc.lower);
      const std::string& lower_root =
          lower.nodes[static_cast<std::size_t>(result.roots[lower.name])].name;
      if (!arc.parent_to_root.empty() && arc.parent_to_root != lower_root) {
        throw GraphError(arc.where, "hyper-arc '" + arc.name + "': parent maps to '" +
                                        arc.parent_to_root + "' but the root of '" + lower.name +
                                        "' is '" + lower_root + "'");
      }
      std::unordered_set<std::string> children(arc.children.begin(), arc.children.end());
      std::unordered_set<std::string> used_child, used_leaf;
      for (const auto& [child, leaf] : arc.child_to_leaf) {
        if (!children.contains(child)) {
          throw GraphError(arc.where, "hyper-arc '" + arc.name + "': mapping names '" + child +
                                          "', which is not one of its children");
        }
        const auto it = std::find_if(lower.nodes.begin(), lower.nodes.end(),
                                     [&](const NodeSpec& n) { return n.name == leaf; });
        if (it == lower.nodes.end() || !IsLeaf(lower, leaf)) {
          throw GraphError(arc.where, "hyper-arc '" + arc.name + "': mapping names '" + leaf +
                                          "', which is not a leaf of lower graph '" + lower.name +
                                          "'");
        }
        if (!it->entangled_graph.empty()) {
          throw GraphError(arc.where, "hyper-arc '" + arc.name + "': lower leaf '" + leaf +
                                          "' is entangled and cannot also be mapped");
        }
        if (!used_child.insert(child).second || !used_leaf.insert(leaf).second) {
          throw GraphError(arc.where, "hyper-arc '" + arc.name + "': mapping uses '" + child +
                                          "' or '" + leaf + "' twice");
        }
      }
    }
    for (const NodeSpec& node : graph.nodes) {
      if (node.entangled_graph.empty()) continue;
      const GraphSpec* target = FindSpec(specs, node.entangled_graph);
      if (target == nullptr) {
        throw GraphError(node.where, "node '" + node.name + "' is entangled with graph '" +
                                         node.entangled_graph + "', which does not exist");
      }
      if (std::none_of(target->nodes.begin(), target->nodes.end(),
                       [&](const NodeSpec& n) { return n.name == node.entangled_node; })) {
        throw GraphError(node.where, "node '" + node.name + "' is entangled with '" +
                                         node.entangled_graph + "/" + node.entangled_node +
                                         "', which does not exist");
      }
      if (target->name == graph.name &&
          !(graph.per_object && node.entangled_instance == InstanceRef::kPrevious)) {
        throw GraphError(node.where, "node '" + node.name +
                                         "' is entangled with a node of its own graph "
                                         "instance (only instance: previous of a per_object "
                                         "graph may refer to its own graph)");
      }
    }
  }
  return result;
}

}  // namespace conchrc::planning::internal
