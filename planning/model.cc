#include "planning/model.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <set>
#include <span>
#include <sstream>
#include <unordered_set>
#include <utility>

#include "planning/spec_validation.h"

namespace conchrc::planning {
namespace {

// Set on a name index's value when the name is not unique (the value keeps the first id).
constexpr std::int32_t kAmbiguous = 1 << 30;

}  // namespace

const char* ToString(RefinedArcCost mode) {
  return mode == RefinedArcCost::kAdditive ? "additive" : "substitute";
}

GraphError::GraphError(const SourceLocation& where, const std::string& message)
    : std::invalid_argument(internal::Where(where) + ": " + message),
      file_(where.file),
      line_(where.line),
      message_(message) {}

namespace {

// Finds `name` (unqualified, or "graph/name") among ids [first, end) of each graph: the short
// index answers unique names at once; an ambiguous one is looked up in the named graph's range.
template <typename Items, typename Range>
std::int32_t Lookup(const Model& model, const Items& items, const NameIndex& short_names,
                    std::string_view name, bool* ambiguous, Range&& range) {
  if (ambiguous != nullptr) *ambiguous = false;
  const auto key_of = [&](std::int32_t v) -> std::string_view {
    return items[static_cast<std::size_t>(v & ~kAmbiguous)].name;
  };
  const std::size_t slash = name.find('/');
  if (slash == std::string_view::npos) {
    const std::int32_t* it = short_names.Find(name, key_of);
    if (it == nullptr) return kNone;
    if ((*it & kAmbiguous) != 0) {
      if (ambiguous != nullptr) *ambiguous = true;
      return kNone;
    }
    return *it;
  }
  const GraphId g = model.FindGraph(name.substr(0, slash));
  const std::string_view item = name.substr(slash + 1);
  if (g == kNone) return kNone;
  const auto [first, end] = range(model.graph(g));
  const std::int32_t* it = short_names.Find(item, key_of);
  if (it == nullptr) return kNone;
  if ((*it & kAmbiguous) == 0) return *it >= first && *it < end ? *it : kNone;
  for (std::int32_t i = first; i < end; ++i)
    if (items[static_cast<std::size_t>(i)].name == item) return i;
  return kNone;
}

// Indexes items[i].name -> i, marking names that are not unique. The items of the seed's range
// are in its index already (their names are unique among them): only the others are inserted.
template <typename Items>
void IndexItems(const Items& items, NameIndex seed, std::int32_t seed_first, NameIndex* index) {
  const auto key_of = [&](std::int32_t v) -> std::string_view {
    return items[static_cast<std::size_t>(v & ~kAmbiguous)].name;
  };
  const std::int32_t seeded_begin = seed_first;
  const std::int32_t seeded_end = seed_first + static_cast<std::int32_t>(seed.size());
  *index = std::move(seed);
  index->Shift(seeded_begin);
  index->Reserve(items.size());
  for (std::int32_t i = 0; i < static_cast<std::int32_t>(items.size()); ++i) {
    if (i == seeded_begin) i = seeded_end;
    if (i == static_cast<std::int32_t>(items.size())) break;
    auto [it, inserted] = index->Emplace(items[static_cast<std::size_t>(i)].name, i, key_of);
    if (!inserted) *it |= kAmbiguous;
  }
}

}  // namespace

Model::Model(const Model& other)
    : name_(other.name_),
      nodes_(other.nodes_),
      arcs_(other.arcs_),
      actions_(other.actions_),
      graphs_(other.graphs_),
      agents_(other.agents_),
      concurrent_(other.concurrent_),
      top_(other.top_),
      objects_(other.objects_),
      refined_arc_cost_(other.refined_arc_cost_),
      warnings_(other.warnings_),
      topo_(other.topo_),
      rank_(other.rank_),
      arc_children_(other.arc_children_),
      unmapped_(other.unmapped_),
      mirror_list_(other.mirror_list_),
      in_list_(other.in_list_),
      out_list_(other.out_list_),
      child_begin_(other.child_begin_),
      unmapped_begin_(other.unmapped_begin_),
      in_begin_(other.in_begin_),
      out_begin_(other.out_begin_),
      mirror_begin_(other.mirror_begin_),
      node_by_short_(other.node_by_short_),
      arc_by_short_(other.arc_by_short_),
      graph_by_name_(other.graph_by_name_),
      agent_by_name_(other.agent_by_name_) {
  PointLists();
  CopyNames();
}

Model& Model::operator=(const Model& other) {
  if (this != &other) *this = Model(other);
  return *this;
}

void Model::CopyNames() {
  names_.Reserve([&] {
    std::size_t bytes = 0;
    for (const Node& node : nodes_) bytes += node.name.size();
    for (const Arc& arc : arcs_) bytes += arc.name.size();
    for (const Action& action : actions_) bytes += action.name.size();
    return bytes;
  }() + 1024);
  // (the names of the files: one copy of each, found by the address of the original's copy)
  std::unordered_map<const char*, std::string_view> files;
  const auto copy_file = [&](SourceView* where) {
    if (where->file.empty()) return;
    const auto [it, inserted] = files.try_emplace(where->file.data());
    if (inserted) it->second = names_.Add(where->file);
    where->file = it->second;
  };
  for (Node& node : nodes_) {
    node.name = names_.Add(node.name);
    copy_file(&node.where);
  }
  for (Arc& arc : arcs_) {
    arc.name = names_.Add(arc.name);
    copy_file(&arc.where);
  }
  for (Action& action : actions_) action.name = names_.Add(action.name);
}

void Model::IndexNames(IndexSeed node_seed, IndexSeed arc_seed) {
  if (nodes_.size() >= static_cast<std::size_t>(kAmbiguous) ||
      arcs_.size() >= static_cast<std::size_t>(kAmbiguous)) {
    std::fprintf(stderr, "planning: more than 2^30 nodes or arcs cannot be indexed\n");
    std::abort();
  }
  IndexItems(nodes_, std::move(node_seed.index), node_seed.first, &node_by_short_);
  IndexItems(arcs_, std::move(arc_seed.index), arc_seed.first, &arc_by_short_);
}

NodeId Model::FindNode(std::string_view name, bool* ambiguous) const {
  return Lookup(*this, nodes_, node_by_short_, name, ambiguous, [](const Graph& g) {
    return std::pair<std::int32_t, std::int32_t>{g.first_node, g.end_node};
  });
}

ArcId Model::FindArc(std::string_view name, bool* ambiguous) const {
  return Lookup(*this, arcs_, arc_by_short_, name, ambiguous, [](const Graph& g) {
    return std::pair<std::int32_t, std::int32_t>{g.first_arc, g.end_arc};
  });
}

GraphId Model::FindGraph(std::string_view name) const {
  const auto it = graph_by_name_.find(std::string(name));
  return it == graph_by_name_.end() ? kNone : it->second;
}

AgentId Model::FindAgent(std::string_view name) const {
  const auto it = agent_by_name_.find(std::string(name));
  return it == agent_by_name_.end() ? kNone : it->second;
}

ActionId Model::FindAction(ArcId arc_id, std::string_view name) const {
  const Arc& a = arc(arc_id);
  for (ActionId i = a.first_action; i < a.first_action + a.action_count; ++i)
    if (action(i).name == name) return i;
  return kNone;
}

std::string Model::QualifiedName(NodeId id) const {
  std::string name = graph(node(id).graph).name + "/";
  return name.append(node(id).name);
}

std::string Model::QualifiedArcName(ArcId id) const {
  std::string name = graph(arc(id).graph).name + "/";
  return name.append(arc(id).name);
}

}  // namespace conchrc::planning
