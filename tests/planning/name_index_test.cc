// The flat name index (planning/name_index.h) against the behaviour of a map.
#include "planning/name_index.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <vector>

namespace conchrc::planning {
namespace {

TEST(NameIndex, FindsWhatWasInsertedAndKeepsTheFirstValue) {
  NameIndex index;
  EXPECT_EQ(index.Find("a"), nullptr);
  const std::string a = "a", b = "b", empty;
  EXPECT_TRUE(index.Emplace(a, 1).second);
  EXPECT_TRUE(index.Emplace(b, 2).second);
  EXPECT_TRUE(index.Emplace(empty, 3).second);
  const auto [value, inserted] = index.Emplace(a, 9);
  EXPECT_FALSE(inserted);
  EXPECT_EQ(*value, 1);
  *value = -5;  // (the model marks ambiguous names so)
  EXPECT_EQ(*index.Find("a"), -5);
  EXPECT_EQ(*index.Find("b"), 2);
  EXPECT_EQ(*index.Find(""), 3);
  EXPECT_EQ(index.Find("c"), nullptr);
  EXPECT_EQ(index.size(), 3u);
}

TEST(NameIndex, AgreesWithAMapThroughGrowth) {
  std::mt19937_64 rng(3);
  std::vector<std::string> names;
  for (int i = 0; i < 20000; ++i) {
    std::string name = std::to_string(rng() % 30000);
    if (i % 7 == 0) name.append("_long_suffix_here");
    names.push_back(std::move(name));
  }
  NameIndex index;  // no Reserve: grows from empty
  std::map<std::string, int> expected;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool inserted = index.Emplace(names[i], static_cast<int>(i)).second;
    EXPECT_EQ(inserted, expected.emplace(names[i], static_cast<int>(i)).second) << names[i];
  }
  EXPECT_EQ(index.size(), expected.size());
  for (const auto& [name, value] : expected) {
    const std::int32_t* found = index.Find(name);
    ASSERT_NE(found, nullptr) << name;
    EXPECT_EQ(*found, value) << name;
  }
  EXPECT_EQ(index.Find("missing"), nullptr);
}

}  // namespace
}  // namespace conchrc::planning
