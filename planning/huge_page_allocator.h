// An allocator for the model's big flat arrays (nodes, arcs, id lists, name indices) that asks
// the kernel for transparent huge pages.
//
// Why: building a model touches fresh memory, and on a virtual machine every first touch of a
// 4 KiB page is a page fault that costs 5-30 us (perf on the 10^5-node table chain: a third of
// its load time was the kernel's fault handler; a loop touching 64 MiB took 460-520 ms in 4 KiB
// pages and 9-242 ms advised as huge pages, at load 8). Blocks of at least kHugePageMinBytes are
// mapped on their own, aligned to 2 MiB and advised MADV_HUGEPAGE (Linux; THP "madvise" or
// "always"), so one fault maps 2 MiB. Where the kernel has no transparent huge pages the advice is
// refused and the block is ordinary memory: nothing else changes.
//
// Blocks of kPooledMinBytes up to 2 MiB are carved, one after another, out of shared 2 MiB
// "chunks" mapped the same way (a chunk is given back when its last block is freed). Why: a cold
// 10^5-node load made about 4,000 faults of 4 KiB in arrays of 64 KiB to 2 MiB (the model's id
// lists, the shift forest's and the lazy costs' arrays), 10-15 us each on the project's machine
// (16 MiB in 4 KiB pages: 50-60 ms of CPU, in 2 MiB pages 1.1-1.4 ms; 2026-12-18). Smaller blocks
// use operator new.
//
// Stateless (every instance equal), so containers using it copy and move like std::vector.
#ifndef CONCHRC_PLANNING_HUGE_PAGE_ALLOCATOR_H_
#define CONCHRC_PLANNING_HUGE_PAGE_ALLOCATOR_H_

#include <cstddef>
#include <memory>
#include <type_traits>
#include <vector>

namespace conchrc::planning {

inline constexpr std::size_t kHugePageBytes = std::size_t{2} << 20;
// (below one huge page, the rounding up would waste more than it saves)
inline constexpr std::size_t kHugePageMinBytes = kHugePageBytes;
// (below it, a block is too small for its page faults to matter; the heap serves it)
inline constexpr std::size_t kPooledMinBytes = std::size_t{64} << 10;

// Bytes mapped by this allocator now, in whole huge pages (for benchmarks: the heap's own
// statistics, such as mallinfo2, do not see these blocks).
std::size_t MappedHugePageBytes();

namespace internal {
// bytes >= kHugePageMinBytes. Throws std::bad_alloc when the mapping fails.
void* MapHugePages(std::size_t bytes);
void UnmapHugePages(void* block, std::size_t bytes);
// kPooledMinBytes <= bytes < kHugePageMinBytes; 64-byte aligned. Thread-safe.
void* PoolAllocate(std::size_t bytes);
void PoolFree(void* block);
}  // namespace internal

template <typename T>
struct HugePageAllocator {
  using value_type = T;
  using is_always_equal = std::true_type;
  HugePageAllocator() = default;
  template <typename U>
  HugePageAllocator(const HugePageAllocator<U>&) {}  // NOLINT: rebinding is implicit

  T* allocate(std::size_t n) {
    static_assert(alignof(T) <= 64);
    if (n * sizeof(T) >= kHugePageMinBytes)
      return static_cast<T*>(internal::MapHugePages(n * sizeof(T)));
    if (n * sizeof(T) >= kPooledMinBytes)
      return static_cast<T*>(internal::PoolAllocate(n * sizeof(T)));
    return std::allocator<T>().allocate(n);
  }
  void deallocate(T* p, std::size_t n) {
    if (n * sizeof(T) >= kHugePageMinBytes) {
      internal::UnmapHugePages(p, n * sizeof(T));
    } else if (n * sizeof(T) >= kPooledMinBytes) {
      internal::PoolFree(p);
    } else {
      std::allocator<T>().deallocate(p, n);
    }
  }
  template <typename U>
  bool operator==(const HugePageAllocator<U>&) const {
    return true;
  }
};

template <typename T>
using HugeVector = std::vector<T, HugePageAllocator<T>>;

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_HUGE_PAGE_ALLOCATOR_H_
