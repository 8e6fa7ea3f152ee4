// Model::Link (model.h): the indices derived from a built model's nodes and arcs.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <span>
#include <utility>
#include <vector>

#include "planning/model.h"
#include "planning/scratch_arena.h"

namespace conchrc::planning {

namespace {

// Offsets (size count + 1) from per-item counts: begin[i + 1] - begin[i] == count of item i.
void CountsToOffsets(HugeVector<std::int32_t>* begin) {
  for (std::size_t i = 1; i < begin->size(); ++i) (*begin)[i] += (*begin)[i - 1];
}

template <typename Id>
std::span<const Id> Slice(const HugeVector<Id>& list, const HugeVector<std::int32_t>& begin,
                          std::size_t i) {
  return std::span<const Id>(list.data() + begin[i],
                             static_cast<std::size_t>(begin[i + 1] - begin[i]));
}

}  // namespace

void Model::PointLists() {
  for (std::size_t a = 0; a < arcs_.size(); ++a) {
    arcs_[a].children = Slice(arc_children_, child_begin_, a);
    arcs_[a].unmapped_children = Slice(unmapped_, unmapped_begin_, a);
  }
  for (std::size_t v = 0; v < nodes_.size(); ++v) {
    nodes_[v].in_arcs = Slice(in_list_, in_begin_, v);
    nodes_[v].out_arcs = Slice(out_list_, out_begin_, v);
    nodes_[v].mirrors = Slice(mirror_list_, mirror_begin_, v);
  }
}

void Model::Link(const SourceLocation& where, IndexSeed node_seed, IndexSeed arc_seed,
                 ScratchArena* scratch) {
  Model& m = *this;
  const ScratchArena::Scope temporaries(*scratch);
  const ScratchAllocator<std::int32_t> ints(scratch);
  const std::size_t node_count = m.nodes_.size(), arc_count = m.arcs_.size();
  // (the builder filled arc_children_, child_begin_, unmapped_ and unmapped_begin_)
  m.child_begin_.resize(arc_count + 1, static_cast<std::int32_t>(m.arc_children_.size()));
  m.unmapped_begin_.resize(arc_count + 1, static_cast<std::int32_t>(m.unmapped_.size()));
  // in, out and mirror lists: counts, offsets, then the ids in arc (node) order
  m.in_begin_.assign(node_count + 1, 0);
  m.out_begin_.assign(node_count + 1, 0);
  m.mirror_begin_.assign(node_count + 1, 0);
  for (std::size_t a = 0; a < arc_count; ++a) {
    ++m.in_begin_[static_cast<std::size_t>(m.arcs_[a].parent) + 1];
    for (std::int32_t k = m.child_begin_[a]; k < m.child_begin_[a + 1]; ++k)
      ++m.out_begin_[static_cast<std::size_t>(m.arc_children_[static_cast<std::size_t>(k)]) + 1];
  }
  for (const Node& node : m.nodes_)
    if (node.mirror_of != kNone) ++m.mirror_begin_[static_cast<std::size_t>(node.mirror_of) + 1];
  CountsToOffsets(&m.in_begin_);
  CountsToOffsets(&m.out_begin_);
  CountsToOffsets(&m.mirror_begin_);
  m.in_list_.resize(static_cast<std::size_t>(m.in_begin_.back()));
  m.out_list_.resize(static_cast<std::size_t>(m.out_begin_.back()));
  m.mirror_list_.resize(static_cast<std::size_t>(m.mirror_begin_.back()));
  {
    ScratchVector<std::int32_t> in_fill(m.in_begin_.begin(), m.in_begin_.end() - 1, ints);
    ScratchVector<std::int32_t> out_fill(m.out_begin_.begin(), m.out_begin_.end() - 1, ints);
    for (std::size_t a = 0; a < arc_count; ++a) {
      const ArcId id = static_cast<ArcId>(a);
      m.in_list_[static_cast<std::size_t>(in_fill[static_cast<std::size_t>(m.arcs_[a].parent)]++)] =
          id;
      for (std::int32_t k = m.child_begin_[a]; k < m.child_begin_[a + 1]; ++k) {
        const std::size_t c =
            static_cast<std::size_t>(m.arc_children_[static_cast<std::size_t>(k)]);
        m.out_list_[static_cast<std::size_t>(out_fill[c]++)] = id;
      }
    }
    ScratchVector<std::int32_t>& mirror_fill = in_fill;  // (reused)
    mirror_fill.assign(m.mirror_begin_.begin(), m.mirror_begin_.end() - 1);
    for (std::size_t v = 0; v < node_count; ++v) {
      const NodeId source = m.nodes_[v].mirror_of;
      if (source == kNone) continue;
      m.mirror_list_[static_cast<std::size_t>(mirror_fill[static_cast<std::size_t>(source)]++)] =
          static_cast<NodeId>(v);
    }
  }
  m.PointLists();
  for (Node& node : m.nodes_) node.leaf = node.in_arcs.empty();
  for (Graph& graph : m.graphs_) {
    graph.leaves.clear();
    for (NodeId v = graph.first_node; v < graph.end_node; ++v)
      if (m.nodes_[static_cast<std::size_t>(v)].leaf) graph.leaves.push_back(v);
  }
  // Global topological order over cost dependencies (Kahn): child -> parent of an unrefined
  // arc (of a refined one too when costs substitute, else only of its unmapped children),
  // lower root -> parent of the refined arc, mirror source -> mirror.
  const std::size_t n = m.nodes_.size();
  ScratchVector<int> indegree(n, 0, ints);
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
  m.IndexNames(std::move(node_seed), std::move(arc_seed));
}

}  // namespace conchrc::planning
