// The names of one graph spec in the order the per-graph validation (spec_validation.cc) looks
// them up, with their hashes computed and their index slots prefetched ahead of the lookups.
// Internal to planning/.
#ifndef CONCHRC_PLANNING_NAME_LOOKUPS_H_
#define CONCHRC_PLANNING_NAME_LOOKUPS_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "planning/model.h"
#include "planning/name_index.h"

namespace conchrc::planning::internal {

// The names ValidateGraphSpec looks up (with arc_pass false: every node's name; true: per arc
// its name, its parent and its children), hashed kAhead lookups before they are needed, with their
// first slot prefetched then and, kAhead / 2 lookups later, the spec entry of the name in that
// slot (what the lookup compares with). Why: at 10^5 nodes the indices are megabytes and every
// lookup was one or two cache misses in a row (perf, the cold 10^5 table load: 70 % of the
// validation's own time on the first slot's load); issued ahead, the misses overlap. The order
// is the validation's: every node's name (node index), then per arc its name (arc index), its
// parent and its children (node index). Only where the names are read: no check, no error.
class NameLookups {
 public:
  NameLookups(const GraphSpec& graph, const NameIndex& nodes, const NameIndex& arcs, bool arc_pass)
      : graph_(graph), nodes_(nodes), arcs_(arcs), arc_pass_(arc_pass) {
    for (std::size_t k = 0; k < kAhead; ++k) Produce();
  }
  // The hash of the next name in the order above. Precondition: called at most once per name of
  // the pass (the validation's lookups, in their order).
  std::uint32_t Next() {
    const std::uint32_t hash = ring_[taken_ % kAhead].hash;
    ++taken_;
    const Pending& half = ring_[(taken_ + kAhead / 2 - 1) % kAhead];
    if (half.node && taken_ + kAhead / 2 - 1 < made_) {
      const std::int32_t v = nodes_.FirstValue(half.hash);
      // (a position of this graph while validating; bounded anyway: the index is the caller's)
      if (v >= 0 && static_cast<std::size_t>(v) < graph_.nodes.size())
        __builtin_prefetch(&graph_.nodes[static_cast<std::size_t>(v)]);
    }
    Produce();
    return hash;
  }

 private:
  static constexpr std::size_t kAhead = 16;
  struct Pending {
    std::uint32_t hash = 0;
    bool node = false;
  };
  // Hashes the lookup at the cursor (if any is left) into the ring and prefetches its slot.
  void Produce() {
    const std::string* name = nullptr;
    bool node = true;
    if (!arc_pass_) {
      if (cursor_ < graph_.nodes.size()) name = &graph_.nodes[cursor_++].name;
    } else {
      while (cursor_ < graph_.arcs.size() && name == nullptr) {
        const ArcSpec& arc = graph_.arcs[cursor_];
        if (part_ == 0) {
          name = &arc.name;
          node = false;
        } else if (part_ == 1) {
          name = &arc.parent;
        } else if (part_ - 2 < arc.children.size()) {
          name = &arc.children[part_ - 2];
        } else {
          ++cursor_;
          part_ = 0;
          continue;
        }
        ++part_;
      }
    }
    if (name == nullptr) return;
    const std::uint32_t hash = NameIndex::Hash(*name);
    (node ? nodes_ : arcs_).Prefetch(hash);
    ring_[made_ % kAhead] = Pending{hash, node && arc_pass_};
    ++made_;
  }

  const GraphSpec& graph_;
  const NameIndex& nodes_;
  const NameIndex& arcs_;
  const bool arc_pass_;
  std::size_t cursor_ = 0, part_ = 0;  // the next lookup to hash
  std::size_t made_ = 0, taken_ = 0;   // lookups hashed, and handed out
  std::array<Pending, kAhead> ring_;
};

}  // namespace conchrc::planning::internal

#endif  // CONCHRC_PLANNING_NAME_LOOKUPS_H_
