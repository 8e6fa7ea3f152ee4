// The flat name index (planning/name_index.h) against the behaviour of a map.
#include "planning/name_index.h"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <string>
#include <string_view>
#include <vector>

namespace conchrc::planning {
namespace {

// The names by value, as the model's and the validation's callers keep them; bit 30 is a flag
// the caller may set on a stored value (the model marks ambiguous names so).
constexpr std::int32_t kFlag = 1 << 30;

// The value found for name, or -1 when there is none.
template <typename KeyOf>
std::int32_t ValueOf(const NameIndex& index, std::string_view name, const KeyOf& key_of) {
  const std::int32_t* found = index.Find(name, key_of);
  return found == nullptr ? -1 : *found;
}

TEST(NameIndex, FindsWhatWasInsertedAndKeepsTheFirstValue) {
  const std::vector<std::string> names = {"", "a", "b", "", "", "", "", "", "", "a"};
  const auto key_of = [&](std::int32_t v) -> const std::string& {
    return names[static_cast<std::size_t>(v & ~kFlag)];
  };
  NameIndex index;
  EXPECT_EQ(index.Find("a", key_of), nullptr);
  EXPECT_TRUE(index.Emplace(names[1], 1, key_of).second);
  EXPECT_TRUE(index.Emplace(names[2], 2, key_of).second);
  EXPECT_TRUE(index.Emplace(names[3], 3, key_of).second);  // the empty name
  const auto [value, inserted] = index.Emplace(names[9], 9, key_of);
  EXPECT_FALSE(inserted);
  EXPECT_EQ(*value, 1);
  *value |= kFlag;
  EXPECT_EQ(ValueOf(index, "a", key_of), 1 | kFlag);
  EXPECT_EQ(ValueOf(index, "b", key_of), 2);
  EXPECT_EQ(ValueOf(index, "", key_of), 3);
  EXPECT_EQ(index.Find("c", key_of), nullptr);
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
  const auto key_of = [&](std::int32_t v) -> const std::string& {
    return names[static_cast<std::size_t>(v)];
  };
  NameIndex index;  // no Reserve: grows from empty
  std::map<std::string, int> expected;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const bool inserted = index.Emplace(names[i], static_cast<int>(i), key_of).second;
    EXPECT_EQ(inserted, expected.emplace(names[i], static_cast<int>(i)).second) << names[i];
  }
  EXPECT_EQ(index.size(), expected.size());
  for (const auto& [name, value] : expected) {
    EXPECT_EQ(ValueOf(index, name, key_of), value) << name;
  }
  EXPECT_EQ(index.Find("missing", key_of), nullptr);
}

TEST(NameIndex, ShiftMovesEveryValueAndKeepsTheNames) {
  // positions 0..n-1 of a graph's names become ids from 100 in a model holding them there
  std::vector<std::string> model_names(100, "other");
  for (int i = 0; i < 50; ++i) model_names.push_back(std::to_string(i).append("n"));
  const auto position_key = [&](std::int32_t v) -> const std::string& {
    return model_names[static_cast<std::size_t>(v) + 100];
  };
  const auto id_key = [&](std::int32_t v) -> const std::string& {
    return model_names[static_cast<std::size_t>(v)];
  };
  NameIndex index;
  for (std::int32_t i = 0; i < 50; ++i) index.Emplace(model_names[100 + i], i, position_key);
  index.Shift(100);
  for (std::int32_t i = 0; i < 50; ++i)
    EXPECT_EQ(ValueOf(index, model_names[100 + i], id_key), 100 + i);
  EXPECT_EQ(index.Find("other", id_key), nullptr);
  EXPECT_EQ(index.size(), 50u);
}

TEST(NameIndex, LookupsWithTheirHashComputedBeforehandAgreeWithThePlainOnes) {
  std::vector<std::string> names;
  for (int i = 0; i < 5000; ++i) names.push_back(std::to_string(i * 7919 % 5000).append("n"));
  const auto key_of = [&](std::int32_t v) -> const std::string& {
    return names[static_cast<std::size_t>(v)];
  };
  NameIndex plain, hashed;
  hashed.Reserve(names.size());
  EXPECT_EQ(hashed.FirstValue(NameIndex::Hash("n1")), -1);  // empty slots
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::uint32_t hash = NameIndex::Hash(names[i]);
    hashed.Prefetch(hash);  // (a hint only: no effect on the contents)
    EXPECT_EQ(hashed.Emplace(names[i], hash, static_cast<int>(i), key_of).second,
              plain.Emplace(names[i], static_cast<int>(i), key_of).second);
  }
  for (const std::string& name : {std::string("0n"), std::string("4999n"), std::string("x")}) {
    const std::int32_t* found = hashed.Find(name, NameIndex::Hash(name), key_of);
    EXPECT_EQ(found == nullptr ? -1 : *found, ValueOf(plain, name, key_of)) << name;
  }
  // the first slot of a stored name's hash holds some stored value
  const std::int32_t first = hashed.FirstValue(NameIndex::Hash("17n"));
  EXPECT_GE(first, 0);
  EXPECT_LT(first, static_cast<std::int32_t>(names.size()));
  NameIndex empty;
  empty.Prefetch(NameIndex::Hash("n1"));
  EXPECT_EQ(empty.FirstValue(NameIndex::Hash("n1")), -1);
  EXPECT_EQ(empty.Find("n1", NameIndex::Hash("n1"), key_of), nullptr);
}

}  // namespace
}  // namespace conchrc::planning
