// The names arena (planning/name_arena.h): copies that keep their address and content while the
// arena grows and after it is moved.
#include "planning/name_arena.h"

#include <gtest/gtest.h>

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace conchrc::planning {
namespace {

TEST(NameArena, ViewsKeepTheirTextThroughGrowthAndMoves) {
  NameArena arena;
  std::vector<std::string> texts;
  std::vector<std::string_view> views;
  // 200,000 names of 1-40 characters: several blocks, one of them huge-page sized
  for (int i = 0; i < 200000; ++i) {
    std::string text = std::to_string(i);
    text.append(static_cast<std::size_t>(i % 31), 'x');
    views.push_back(arena.Add(text));
    texts.push_back(std::move(text));
  }
  EXPECT_GT(arena.blocks(), 1u);
  const char* first = views.front().data();
  NameArena moved = std::move(arena);
  EXPECT_EQ(views.front().data(), first);
  std::size_t bytes = 0;
  for (std::size_t i = 0; i < texts.size(); ++i) {
    ASSERT_EQ(views[i], texts[i]) << i;
    bytes += texts[i].size();
  }
  EXPECT_EQ(moved.bytes(), bytes);
}

TEST(NameArena, AddsASuffixAndGivesEmptyViewsForEmptyText) {
  NameArena arena;
  const std::string_view a = arena.Add("leg", "#2");
  EXPECT_EQ(a, "leg#2");
  EXPECT_TRUE(arena.Add("").empty());
  EXPECT_EQ(arena.Add("", "#1"), "#1");
  EXPECT_EQ(arena.bytes(), 7u);
  // a text larger than any block gets a block of its own
  const std::string big(3 << 20, 'b');
  EXPECT_EQ(arena.Add(big), big);
  EXPECT_EQ(a, "leg#2");
}

TEST(NameArena, ReserveKeepsLaterNamesInOneBlock) {
  NameArena arena;
  arena.Reserve(1 << 16);
  const std::size_t blocks = arena.blocks();
  for (int i = 0; i < 1000; ++i) arena.Add("0123456789");
  EXPECT_EQ(arena.blocks(), blocks);
}

}  // namespace
}  // namespace conchrc::planning
