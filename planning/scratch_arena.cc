#include "planning/scratch_arena.h"

#include <algorithm>

#include "planning/huge_page_allocator.h"

namespace conchrc::planning {

namespace {
// (a block of half a huge page or more is made whole: the page is faulted in whole anyway)
std::size_t BlockSize(std::size_t bytes) {
  bytes = std::max<std::size_t>(bytes, 1024);
  if (bytes >= kHugePageBytes / 2)
    bytes = (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  return bytes;
}
}  // namespace

ScratchArena::~ScratchArena() {
  for (const Block& block : blocks_)
    HugePageAllocator<std::byte>().deallocate(block.data, block.size);
}

void* ScratchArena::Allocate(std::size_t bytes, std::size_t align) {
  bytes = std::max<std::size_t>(bytes, 1);
  for (; current_ < blocks_.size(); ++current_, used_ = 0) {
    const Block& block = blocks_[current_];
    const std::size_t at = (used_ + align - 1) & ~(align - 1);
    if (at <= block.size && bytes <= block.size - at) {
      used_ = at + bytes;
      return block.data + at;
    }
  }
  const std::size_t size =
      BlockSize(std::max({bytes, blocks_.empty() ? first_block_ : 2 * blocks_.back().size}));
  blocks_.push_back(Block{HugePageAllocator<std::byte>().allocate(size), size});
  current_ = blocks_.size() - 1;
  used_ = bytes;
  return blocks_.back().data;
}

std::size_t ScratchArena::reserved_bytes() const {
  std::size_t total = 0;
  for (const Block& block : blocks_) total += block.size;
  return total;
}

}  // namespace conchrc::planning
