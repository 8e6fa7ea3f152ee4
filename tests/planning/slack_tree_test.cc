// planning/slack_tree: random range shifts, assignments and searches against a plain array.
#include "planning/slack_tree.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace conchrc::planning {
namespace {

TEST(SlackTree, ShiftsAssignmentsAndSearchesAgreeWithAPlainArray) {
  for (std::size_t slots : {0u, 1u, 2u, 3u, 7u, 64u, 100u}) {
    std::mt19937_64 rng(slots);
    auto uniform = [&](std::int64_t lo, std::int64_t hi) {
      return std::uniform_int_distribution<std::int64_t>(lo, hi)(rng);
    };
    std::vector<std::pair<std::int64_t, std::int64_t>> keys(slots);
    for (auto& [below, above] : keys) {
      below = uniform(0, 3) == 0 ? SlackTree::kNoSlack : uniform(0, 20);
      above = uniform(0, 3) == 0 ? SlackTree::kNoSlack : uniform(0, 20);
    }
    SlackTree tree;
    tree.Build(keys);
    ASSERT_EQ(tree.size(), slots);
    for (int op = 0; op < 2000; ++op) {
      const std::size_t from = slots == 0 ? 0 : static_cast<std::size_t>(uniform(0, slots));
      const std::size_t to =
          slots == 0 ? 0
                     : static_cast<std::size_t>(uniform(static_cast<std::int64_t>(from), slots));
      switch (uniform(0, 2)) {
        case 0: {
          const std::int64_t delta = uniform(-6, 6);
          tree.Shift(from, to, delta);
          for (std::size_t k = from; k < to; ++k) keys[k].first -= delta, keys[k].second += delta;
          break;
        }
        case 1:
          if (from < slots) {
            keys[from] = {uniform(-2, 20),
                          uniform(0, 3) == 0 ? SlackTree::kNoSlack : uniform(0, 20)};
            tree.Assign(from, keys[from].first, keys[from].second);
          }
          break;
        default: {
          std::size_t expected = to;
          for (std::size_t k = from; k < to && expected == to; ++k)
            if (keys[k].first < 0 || keys[k].second < 0) expected = k;
          ASSERT_EQ(tree.FirstNegative(from, to), expected) << "slots " << slots << " op " << op;
        }
      }
      for (std::size_t k = 0; k < slots; ++k) ASSERT_EQ(tree.Keys(k), keys[k]) << k;
    }
  }
}

TEST(SlackTree, ARiseRunsTheSlackOutAndAFallTheOtherKey) {
  SlackTree tree;
  tree.Build({{5, SlackTree::kNoSlack}, {0, 0}, {SlackTree::kNoSlack, SlackTree::kNoSlack}});
  EXPECT_EQ(tree.FirstNegative(0, 3), 3u);  // nothing negative yet
  tree.Shift(0, 3, 1);                      // a rise of 1: the held slot 1 goes first
  EXPECT_EQ(tree.FirstNegative(0, 3), 1u);
  EXPECT_EQ(tree.FirstNegative(2, 3), 3u);
  tree.Assign(1, 0, 0);
  tree.Shift(0, 3, 5);  // slot 0's slack of 5 is used up by the rises of 6
  EXPECT_EQ(tree.FirstNegative(0, 3), 0u);
  tree.Shift(0, 3, -6);  // slot 1 fell by 1 from its assignment
  EXPECT_EQ(tree.FirstNegative(0, 3), 1u);
  EXPECT_EQ(tree.Keys(1), std::make_pair(std::int64_t{1}, std::int64_t{-1}));
}

}  // namespace
}  // namespace conchrc::planning
