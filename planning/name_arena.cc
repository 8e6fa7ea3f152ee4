#include "planning/name_arena.h"

#include <algorithm>

namespace conchrc::planning {
namespace {

// The first block's size; each new block doubles the last, up to one huge page (a block of a
// huge page or more is mapped on its own: huge_page_allocator.h).
constexpr std::size_t kFirstBlockBytes = 4096;

}  // namespace

void NameArena::NewBlock(std::size_t at_least) {
  const std::size_t last = blocks_.empty() ? kFirstBlockBytes / 2 : blocks_.back().capacity();
  HugeVector<char> block;
  block.reserve(std::max(at_least, std::min(2 * last, kHugePageBytes)));
  blocks_.push_back(std::move(block));
}

void NameArena::Reserve(std::size_t bytes) {
  if (blocks_.empty() || blocks_.back().capacity() - blocks_.back().size() < bytes) NewBlock(bytes);
}

std::string_view NameArena::Add(std::string_view text, std::string_view suffix) {
  const std::size_t size = text.size() + suffix.size();
  if (size == 0) return {};
  Reserve(size);
  HugeVector<char>& block = blocks_.back();
  const std::size_t start = block.size();
  block.insert(block.end(), text.begin(), text.end());
  block.insert(block.end(), suffix.begin(), suffix.end());
  bytes_ += size;
  return std::string_view(block.data() + start, size);
}

}  // namespace conchrc::planning
