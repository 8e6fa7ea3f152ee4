#include "planning/huge_page_allocator.h"

#include <sys/mman.h>

#include <atomic>
#include <cstdint>
#include <new>

namespace conchrc::planning {
namespace {

std::atomic<std::size_t> mapped_bytes{0};

std::size_t RoundUp(std::size_t bytes) {
  return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

}  // namespace

std::size_t MappedHugePageBytes() { return mapped_bytes.load(std::memory_order_relaxed); }

namespace internal {

void* MapHugePages(std::size_t bytes) {
  const std::size_t size = RoundUp(bytes);
  // one huge page more than needed, so that an aligned block fits; the rest is given back
  void* raw = mmap(nullptr, size + kHugePageBytes, PROT_READ | PROT_WRITE,
                   MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (raw == MAP_FAILED) throw std::bad_alloc();
  const std::uintptr_t start = reinterpret_cast<std::uintptr_t>(raw);
  const std::uintptr_t aligned = (start + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
  if (aligned > start) munmap(raw, aligned - start);
  const std::uintptr_t tail = aligned + size, end = start + size + kHugePageBytes;
  if (end > tail) munmap(reinterpret_cast<void*>(tail), end - tail);
  void* block = reinterpret_cast<void*>(aligned);
  // (refused without transparent huge pages: the block is then ordinary memory)
  madvise(block, size, MADV_HUGEPAGE);
  mapped_bytes.fetch_add(size, std::memory_order_relaxed);
  return block;
}

void UnmapHugePages(void* block, std::size_t bytes) {
  munmap(block, RoundUp(bytes));
  mapped_bytes.fetch_sub(RoundUp(bytes), std::memory_order_relaxed);
}

}  // namespace internal
}  // namespace conchrc::planning
