// The huge-page allocator (planning/huge_page_allocator.h): vectors above and below the 2 MiB
// threshold hold, copy, move and grow like std::vector; big blocks are 2 MiB aligned; blocks of
// 64 KiB to 2 MiB share pooled 2 MiB chunks, given back with their last block.
#include "planning/huge_page_allocator.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <numeric>
#include <utility>

namespace conchrc::planning {
namespace {

TEST(HugePageAllocator, BigVectorsBehaveLikeVectors) {
  const std::size_t big = 3 * kHugePageBytes / sizeof(std::int32_t) + 17;  // not a whole page
  const std::size_t mapped = MappedHugePageBytes();
  HugeVector<std::int32_t> v(big);
  EXPECT_EQ(MappedHugePageBytes(), mapped + 4 * kHugePageBytes);  // whole pages
  std::iota(v.begin(), v.end(), 0);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(v.data()) % kHugePageBytes, 0u);
  HugeVector<std::int32_t> copy = v;
  EXPECT_EQ(copy, v);
  EXPECT_NE(copy.data(), v.data());
  const std::int32_t* data = v.data();
  HugeVector<std::int32_t> moved = std::move(v);
  EXPECT_EQ(moved.data(), data);  // a move keeps the block
  moved.resize(2 * big, 7);       // growth: a new block, the old one given back
  ASSERT_EQ(moved.size(), 2 * big);
  EXPECT_EQ(moved[big - 1], static_cast<std::int32_t>(big - 1));
  EXPECT_EQ(moved[2 * big - 1], 7);
  EXPECT_EQ(copy.back(), static_cast<std::int32_t>(big - 1));
}

TEST(HugePageAllocator, SmallVectorsUseTheHeap) {
  HugeVector<double> v;
  for (int i = 0; i < 1000; ++i) v.push_back(i * 0.5);
  EXPECT_EQ(v.size(), 1000u);
  EXPECT_EQ(v[999], 499.5);
  EXPECT_TRUE(HugePageAllocator<int>() == HugePageAllocator<double>());
}

TEST(HugePageAllocator, MidSizeBlocksShareAChunkThatGoesWithTheLastOfThem) {
  const auto chunk = [](const void* p) {
    return reinterpret_cast<std::uintptr_t>(p) / kHugePageBytes;
  };
  // the filler fits a chunk only from its start (after the 64-byte header): a fresh or empty one
  HugeVector<char> filler(kHugePageBytes - 2 * kPooledMinBytes - 64, 'f');
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(filler.data()) % kHugePageBytes, 64u);
  HugeVector<char> a(kPooledMinBytes, 'a');  // the chunk's rest holds it
  EXPECT_EQ(chunk(a.data()), chunk(filler.data()));
  const std::size_t mapped = MappedHugePageBytes();
  {
    HugeVector<char> b(2 * kPooledMinBytes, 'b');  // no room left: a new chunk
    EXPECT_NE(chunk(b.data()), chunk(a.data()));
    EXPECT_EQ(MappedHugePageBytes(), mapped + kHugePageBytes);
    filler = HugeVector<char>();
    EXPECT_EQ(a.front(), 'a');
    EXPECT_EQ(MappedHugePageBytes(), mapped + kHugePageBytes);  // a still holds the first chunk
    a = HugeVector<char>();
    EXPECT_EQ(MappedHugePageBytes(), mapped);  // given back with its last block
    EXPECT_EQ(b.back(), 'b');
  }
  HugeVector<char> c(kPooledMinBytes, 'c');  // the chunk being carved is reused from its start
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(c.data()) % kHugePageBytes, 64u);
  EXPECT_EQ(MappedHugePageBytes(), mapped);
}

}  // namespace
}  // namespace conchrc::planning
