// The load's scratch arena (planning/scratch_arena.h): aligned bump allocations, a Scope gives
// its memory back to the next allocations, containers on it behave like std::vector.
#include "planning/scratch_arena.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <utility>

#include "planning/huge_page_allocator.h"

namespace conchrc::planning {
namespace {

TEST(ScratchArena, AScopeGivesItsMemoryToTheNextAllocations) {
  ScratchArena arena(4096);
  void* kept = arena.Allocate(100, 8);
  void* first = nullptr;
  {
    const ScratchArena::Scope scope(arena);
    first = arena.Allocate(1000, 16);
    EXPECT_EQ(reinterpret_cast<std::uintptr_t>(first) % 16, 0u);
    EXPECT_NE(first, kept);
  }
  {
    const ScratchArena::Scope scope(arena);
    EXPECT_EQ(arena.Allocate(1000, 16), first);  // the same bytes again
  }
  EXPECT_EQ(arena.blocks(), 1u);
  // beyond the first block: another one, given back to later scopes the same way
  void* big = nullptr;
  {
    const ScratchArena::Scope scope(arena);
    big = arena.Allocate(10000, 8);
    EXPECT_EQ(arena.blocks(), 2u);
  }
  {
    const ScratchArena::Scope scope(arena);
    EXPECT_NE(arena.Allocate(3000, 8), big);  // fits the first block's rest
    EXPECT_EQ(arena.Allocate(10000, 8), big);
  }
  EXPECT_EQ(arena.blocks(), 2u);
  EXPECT_GE(arena.reserved_bytes(), 4096u + 10000u);
}

TEST(ScratchArena, VectorsOnItHoldGrowAndCopyLikeVectors) {
  ScratchArena arena;
  const ScratchArena::Scope scope(arena);
  ScratchVector<std::int32_t> v(1000, 0, ScratchAllocator<std::int32_t>(&arena));
  std::iota(v.begin(), v.end(), 0);
  for (int i = 0; i < 5000; ++i) v.push_back(i);
  ASSERT_EQ(v.size(), 6000u);
  EXPECT_EQ(v[999], 999);
  EXPECT_EQ(v[5999], 4999);
  ScratchVector<std::int32_t> copy = v;
  EXPECT_EQ(copy, v);
  EXPECT_EQ(copy.get_allocator().arena(), &arena);
  ScratchVector<std::int32_t> moved;
  moved = std::move(copy);  // takes the arena along
  EXPECT_EQ(moved.get_allocator().arena(), &arena);
  EXPECT_EQ(moved, v);
  ScratchVector<double> on_the_heap(3, 1.5);  // no arena: operator new
  EXPECT_EQ(on_the_heap.get_allocator().arena(), nullptr);
  EXPECT_EQ(on_the_heap[2], 1.5);
}

TEST(ScratchArena, BlocksOfHalfAHugePageOrMoreAreWholeHugePages) {
  const std::size_t mapped = MappedHugePageBytes();
  {
    ScratchArena arena(3 * kHugePageBytes / 4);  // 1.5 MiB
    (void)arena.Allocate(64, 8);
    EXPECT_EQ(arena.reserved_bytes(), kHugePageBytes);
    EXPECT_EQ(MappedHugePageBytes(), mapped + kHugePageBytes);
  }
  EXPECT_EQ(MappedHugePageBytes(), mapped);  // given back with the arena
}

}  // namespace
}  // namespace conchrc::planning
