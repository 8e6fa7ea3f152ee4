// Memory for the temporary arrays of a load (validation, Model::Link, the shift forest, the cost
// DP): one bump allocator over a few big blocks, whose memory a finished phase hands to the next.
//
// Why: on the project's machine (a PVM guest) every first touch of a fresh 4 KiB page is a page
// fault of 10-15 us (16 MiB touched in 4 KiB pages: 50-60 ms of CPU; in 2 MiB pages: 1.1-1.4 ms,
// 2026-12-18). A cold 10^5 table load took about 4,500 such faults, most of them in temporary
// std::vectors of a few hundred KiB each (validation's CSR, its cycle search's stack, the
// forest's child lists, the Fenwick trees' inputs): glibc maps those fresh and unmaps them again
// when they are freed. Here blocks of at least 2 MiB come from HugePageAllocator (one fault per
// 2 MiB), and a Scope gives back everything allocated inside it, so the next phase reuses pages
// that are already there instead of touching new ones.
//
// Not thread-safe (one arena per load, on the loading thread). Deallocating through the
// allocator does nothing: memory comes back when the innermost Scope around it ends (or with
// the arena). Untouched parts of a block cost nothing, so a generous first block is free.
#ifndef CONCHRC_PLANNING_SCRATCH_ARENA_H_
#define CONCHRC_PLANNING_SCRATCH_ARENA_H_

#include <cstddef>
#include <type_traits>
#include <vector>

namespace conchrc::planning {

class ScratchArena {
 public:
  // `first_block` bytes are reserved at the first allocation (more blocks follow when needed).
  explicit ScratchArena(std::size_t first_block = 0) : first_block_(first_block) {}
  ~ScratchArena();
  ScratchArena(const ScratchArena&) = delete;
  ScratchArena& operator=(const ScratchArena&) = delete;

  // `bytes` with the given alignment (a power of two, at most alignof(std::max_align_t)).
  void* Allocate(std::size_t bytes, std::size_t align);

  // Everything allocated while a Scope lives is given back when it ends (its memory is then
  // reused by later allocations). Scopes nest; containers using the arena's memory must not
  // outlive the Scope they were allocated in (declare the Scope first).
  class Scope {
   public:
    explicit Scope(ScratchArena& arena)
        : arena_(arena), block_(arena.current_), used_(arena.used_) {}
    ~Scope() {
      arena_.current_ = block_;
      arena_.used_ = used_;
    }
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    ScratchArena& arena_;
    std::size_t block_, used_;
  };

  // Blocks and their total size (for tests and benchmarks).
  std::size_t blocks() const { return blocks_.size(); }
  std::size_t reserved_bytes() const;

 private:
  struct Block {
    std::byte* data;
    std::size_t size;
  };
  std::size_t first_block_;
  std::vector<Block> blocks_;
  // Blocks before current_ and the first used_ bytes of blocks_[current_] hold live data; every
  // block after current_ is free.
  std::size_t current_ = 0;
  std::size_t used_ = 0;
};

// A std allocator on a ScratchArena; without an arena (default-constructed) it is operator new.
template <typename T>
class ScratchAllocator {
 public:
  using value_type = T;
  // (a container moved or copied into another takes its arena along)
  using propagate_on_container_move_assignment = std::true_type;
  using propagate_on_container_copy_assignment = std::true_type;
  using propagate_on_container_swap = std::true_type;
  ScratchAllocator() = default;
  explicit ScratchAllocator(ScratchArena* arena) : arena_(arena) {}
  template <typename U>
  ScratchAllocator(const ScratchAllocator<U>& other)  // NOLINT: rebinding is implicit
      : arena_(other.arena()) {}

  T* allocate(std::size_t n) {
    static_assert(alignof(T) <= alignof(std::max_align_t));
    if (arena_ == nullptr) return static_cast<T*>(::operator new(n * sizeof(T)));
    return static_cast<T*>(arena_->Allocate(n * sizeof(T), alignof(T)));
  }
  void deallocate(T* p, std::size_t) {
    if (arena_ == nullptr) ::operator delete(p);
  }
  ScratchArena* arena() const { return arena_; }
  template <typename U>
  bool operator==(const ScratchAllocator<U>& other) const {
    return arena_ == other.arena();
  }

 private:
  ScratchArena* arena_ = nullptr;
};

template <typename T>
using ScratchVector = std::vector<T, ScratchAllocator<T>>;

}  // namespace conchrc::planning

#endif  // CONCHRC_PLANNING_SCRATCH_ARENA_H_
