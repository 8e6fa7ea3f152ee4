// The characters of a model's names (nodes, hyper-arcs, actions, the files they came from) in a
// few big blocks that never move, so that a name is a std::string_view into them.
//
// Why: a std::string per name was one heap block per node and arc for every name longer than 15
// characters (the table chain's "Leg12345_Plate_connected": 266,661 allocations at 10^5 nodes)
// and 32 bytes in every Node and Arc; the views are 16 bytes and the characters lie in one
// sequential run per block, written once.
//
// Blocks are allocated at their full size and only appended to, so a view stays valid as long as
// the arena; moving the arena keeps the blocks (and so the views). It cannot be copied: an owner
// that is copied re-adds its names to a new arena (Model's copy constructor).
#ifndef CONCHRC_PLANNING_NAME_ARENA_H_
#define CONCHRC_PLANNING_NAME_ARENA_H_

#include <cstddef>
#include <string_view>
#include <vector>

#include "planning/huge_page_allocator.h"

namespace conchrc::planning {

class NameArena {
 public:
  NameArena() = default;
  NameArena(const NameArena&) = delete;
  NameArena& operator=(const NameArena&) = delete;
  NameArena(NameArena&&) noexcept = default;
  NameArena& operator=(NameArena&&) noexcept = default;

  // Makes room for `bytes` more characters in the current block (a hint: fewer, fuller blocks).
  void Reserve(std::size_t bytes);
  // A copy of text + suffix, valid as long as the arena. The empty text gives an empty view.
  std::string_view Add(std::string_view text, std::string_view suffix = {});
  // Characters held (the blocks' capacity may be larger).
  std::size_t bytes() const { return bytes_; }
  // Number of blocks allocated.
  std::size_t blocks() const { return blocks_.size(); }

 private:
  void NewBlock(std::size_t at_least);
  // each reserved once to its capacity and never grown past it: its data never moves
  std::vector<HugeVector<char>> blocks_;
  std::size_t bytes_ = 0;
};

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_NAME_ARENA_H_
