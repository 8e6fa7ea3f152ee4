// Model::Link (model.h): the indices derived from a built model's nodes and arcs.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "planning/model.h"

namespace conchrc::planning {

void Model::Link(const SourceLocation& where) {
  Model& m = *this;
  for (Node& node : m.nodes_) {
    node.in_arcs.clear();
    node.out_arcs.clear();
    node.mirrors.clear();
  }
  {  // exact sizes first: one allocation per list
    std::vector<std::pair<int, int>> counts(m.nodes_.size(), {0, 0});
    for (const Arc& arc : m.arcs_) {
      ++counts[static_cast<std::size_t>(arc.parent)].first;
      for (NodeId c : arc.children) ++counts[static_cast<std::size_t>(c)].second;
    }
    for (std::size_t v = 0; v < m.nodes_.size(); ++v) {
      m.nodes_[v].in_arcs.reserve(static_cast<std::size_t>(counts[v].first));
      m.nodes_[v].out_arcs.reserve(static_cast<std::size_t>(counts[v].second));
    }
  }
  for (ArcId a = 0; a < static_cast<ArcId>(m.arcs_.size()); ++a) {
    const Arc& arc = m.arcs_[static_cast<std::size_t>(a)];
    m.nodes_[static_cast<std::size_t>(arc.parent)].in_arcs.push_back(a);
    for (NodeId c : arc.children) m.nodes_[static_cast<std::size_t>(c)].out_arcs.push_back(a);
  }
  for (NodeId v = 0; v < static_cast<NodeId>(m.nodes_.size()); ++v) {
    Node& node = m.nodes_[static_cast<std::size_t>(v)];
    node.leaf = node.in_arcs.empty();
    if (node.mirror_of != kNone)
      m.nodes_[static_cast<std::size_t>(node.mirror_of)].mirrors.push_back(v);
  }
  for (Graph& graph : m.graphs_) {
    graph.leaves.clear();
    for (NodeId v = graph.first_node; v < graph.end_node; ++v)
      if (m.nodes_[static_cast<std::size_t>(v)].leaf) graph.leaves.push_back(v);
  }
  // Global topological order over cost dependencies (Kahn): child -> parent of an unrefined
  // arc (of a refined one too when costs substitute, else only of its unmapped children),
  // lower root -> parent of the refined arc, mirror source -> mirror.
  const std::size_t n = m.nodes_.size();
  std::vector<int> indegree(n, 0);
  auto for_each_dependent = [&](NodeId v, auto&& fn) {
    const Node& node = m.nodes_[static_cast<std::size_t>(v)];
    for (ArcId a : node.out_arcs) {
      const Arc& arc = m.arcs_[static_cast<std::size_t>(a)];
      if (arc.lower == kNone || m.refined_arc_cost_ == RefinedArcCost::kSubstitute ||
          std::find(arc.unmapped_children.begin(), arc.unmapped_children.end(), v) !=
              arc.unmapped_children.end())
        fn(arc.parent);
    }
    if (node.refined_root_of != kNone)
      fn(m.arcs_[static_cast<std::size_t>(node.refined_root_of)].parent);
    for (NodeId mirror : node.mirrors) fn(mirror);
  };
  for (NodeId v = 0; v < static_cast<NodeId>(n); ++v)
    for_each_dependent(v, [&](NodeId d) { ++indegree[static_cast<std::size_t>(d)]; });
  m.topo_.clear();
  m.topo_.reserve(n);
  for (NodeId v = 0; v < static_cast<NodeId>(n); ++v)
    if (indegree[static_cast<std::size_t>(v)] == 0) m.topo_.push_back(v);
  for (std::size_t i = 0; i < m.topo_.size(); ++i) {
    for_each_dependent(m.topo_[i], [&](NodeId d) {
      if (--indegree[static_cast<std::size_t>(d)] == 0) m.topo_.push_back(d);
    });
  }
  if (m.topo_.size() != n) {
    for (NodeId v = 0; v < static_cast<NodeId>(n); ++v) {
      const Node& node = m.nodes_[static_cast<std::size_t>(v)];
      if (indegree[static_cast<std::size_t>(v)] > 0 && node.entangled) {
        throw GraphError(node.where, "cycle through entanglements: node '" + m.QualifiedName(v) +
                                         "' mirrors '" + m.QualifiedName(node.mirror_of) +
                                         "', which depends on it");
      }
    }
    throw GraphError(where, "cycle through entanglements or lower layers");
  }
  m.rank_.assign(n, 0);
  for (std::size_t i = 0; i < n; ++i)
    m.rank_[static_cast<std::size_t>(m.topo_[i])] = static_cast<int>(i);
  m.IndexNames();
}

}  // namespace conchrc::planning
