#include "planning/huge_page_allocator.h"

#include <sys/mman.h>

#include <atomic>
#include <cstdint>
#include <mutex>
#include <new>

namespace conchrc::planning {
namespace {

std::atomic<std::size_t> mapped_bytes{0};

std::size_t RoundUp(std::size_t bytes) {
  return (bytes + kHugePageBytes - 1) / kHugePageBytes * kHugePageBytes;
}

// The pool's chunks: 2 MiB aligned, so a block's chunk is its address rounded down; the header,
// at the chunk's start, counts the bytes handed out (bump) and the blocks still live.
struct ChunkHeader {
  std::size_t used;
  std::size_t live;
};
constexpr std::size_t kHeaderBytes = 64;
std::mutex pool_mutex;
std::byte* current_chunk = nullptr;  // the chunk blocks are carved from (guarded by pool_mutex)

ChunkHeader* HeaderOf(void* block) {
  return reinterpret_cast<ChunkHeader*>(reinterpret_cast<std::uintptr_t>(block) &
                                        ~(std::uintptr_t{kHugePageBytes} - 1));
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

void* PoolAllocate(std::size_t bytes) {
  bytes = (bytes + kHeaderBytes - 1) / kHeaderBytes * kHeaderBytes;
  const std::lock_guard<std::mutex> lock(pool_mutex);
  if (current_chunk == nullptr ||
      reinterpret_cast<ChunkHeader*>(current_chunk)->used + bytes > kHugePageBytes) {
    // (a full chunk stays until its last block is freed; an empty one is given back now)
    if (current_chunk != nullptr && reinterpret_cast<ChunkHeader*>(current_chunk)->live == 0)
      UnmapHugePages(current_chunk, kHugePageBytes);
    current_chunk = static_cast<std::byte*>(MapHugePages(kHugePageBytes));
    *reinterpret_cast<ChunkHeader*>(current_chunk) = ChunkHeader{kHeaderBytes, 0};
  }
  ChunkHeader* header = reinterpret_cast<ChunkHeader*>(current_chunk);
  void* block = current_chunk + header->used;
  header->used += bytes;
  ++header->live;
  return block;
}

void PoolFree(void* block) {
  const std::lock_guard<std::mutex> lock(pool_mutex);
  ChunkHeader* header = HeaderOf(block);
  if (--header->live > 0) return;
  if (reinterpret_cast<std::byte*>(header) == current_chunk) {
    header->used = kHeaderBytes;  // (the chunk being carved: reused from its start)
  } else {
    UnmapHugePages(header, kHugePageBytes);
  }
}

}  // namespace internal
}  // namespace conchrc::planning
