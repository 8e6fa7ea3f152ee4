#include "planning/model.h"

#include <algorithm>
#include <functional>
#include <set>
#include <span>
#include <sstream>
#include <unordered_set>
#include <utility>

#include "planning/spec_validation.h"

namespace conchrc::planning {
namespace {

constexpr NodeId kAmbiguous = kNone - 1;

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
  const std::size_t slash = name.find('/');
  if (slash == std::string_view::npos) {
    const std::int32_t* it = short_names.Find(name);
    if (it == nullptr) return kNone;
    if (*it == kAmbiguous) {
      if (ambiguous != nullptr) *ambiguous = true;
      return kNone;
    }
    return *it;
  }
  const GraphId g = model.FindGraph(name.substr(0, slash));
  const std::string_view item = name.substr(slash + 1);
  if (g == kNone) return kNone;
  const auto [first, end] = range(model.graph(g));
  const std::int32_t* it = short_names.Find(item);
  if (it == nullptr) return kNone;
  if (*it != kAmbiguous) return *it >= first && *it < end ? *it : kNone;
  for (std::int32_t i = first; i < end; ++i)
    if (items[static_cast<std::size_t>(i)].name == item) return i;
  return kNone;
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
      graph_by_name_(other.graph_by_name_),
      agent_by_name_(other.agent_by_name_) {
  IndexNames();
}

Model& Model::operator=(const Model& other) {
  if (this != &other) *this = Model(other);
  return *this;
}

void Model::IndexNames() {
  node_by_short_.Clear();
  arc_by_short_.Clear();
  node_by_short_.Reserve(nodes_.size());
  arc_by_short_.Reserve(arcs_.size());
  for (NodeId v = 0; v < static_cast<NodeId>(nodes_.size()); ++v) {
    auto [it, inserted] = node_by_short_.Emplace(nodes_[static_cast<std::size_t>(v)].name, v);
    if (!inserted) *it = kAmbiguous;
  }
  for (ArcId a = 0; a < static_cast<ArcId>(arcs_.size()); ++a) {
    auto [it, inserted] = arc_by_short_.Emplace(arcs_[static_cast<std::size_t>(a)].name, a);
    if (!inserted) *it = kAmbiguous;
  }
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
  return graph(node(id).graph).name + "/" + node(id).name;
}

std::string Model::QualifiedArcName(ArcId id) const {
  return graph(arc(id).graph).name + "/" + arc(id).name;
}

}  // namespace conchrc::planning
