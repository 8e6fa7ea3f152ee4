#include "bridge/bag_writer.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "bag_reader.h"
#include "temp_folder.h"

namespace conchrc::bridge {
namespace {

using conchrc::testing::ReadWithRosbag;
using nlohmann::json;

// std_msgs/String and std_msgs/Bool, as genmsg defines them.
const BagConnection kChatter{"/chatter", "std_msgs/String", "992ce8a1687cec8c8bd883ec73ca41d1",
                             "string data\n"};
const BagConnection kFlag{"/flag", "std_msgs/Bool", "8b94c1b53db61fb6aed406028ad6332a",
                          "bool data\n"};

std::string SerializedString(const std::string& text) {  // uint32 length, then the bytes
  std::string out(4, '\0');
  const auto length = static_cast<std::uint32_t>(text.size());
  for (int i = 0; i < 4; ++i)
    out[static_cast<std::size_t>(i)] = static_cast<char>(length >> (8 * i));
  return out + text;
}

void Write(BagWriter& bag, std::uint32_t connection, BagTime time, const std::string& bytes) {
  bag.Write(connection, time, reinterpret_cast<const std::uint8_t*>(bytes.data()), bytes.size());
}

TEST(BagWriterTest, RosbagReadsWhatWasWrittenInOrderAcrossChunks) {
  conchrc::testing::TempFolder folder;
  const std::filesystem::path path = folder.path() / "run.bag";
  BagWriter bag(path.string(), /*chunk_bytes=*/64);  // a few messages per chunk
  const std::uint32_t chatter = bag.Connect(kChatter);
  const std::uint32_t flag = bag.Connect(kFlag);
  EXPECT_EQ(bag.Connect(kChatter), chatter);
  for (std::uint32_t i = 0; i < 20; ++i) {
    Write(bag, chatter, {100 + i, 5000}, SerializedString("message " + std::to_string(i)));
    if (i % 4 == 0) Write(bag, flag, {100 + i, 7000}, std::string(1, i % 8 == 0 ? '\1' : '\0'));
  }
  Write(bag, chatter, {50, 0}, SerializedString("late"));  // a clock gone back: at the last time
  EXPECT_FALSE(std::filesystem::exists(path));             // only the partial file until Close
  bag.Close();
  ASSERT_TRUE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));

  const json read = ReadWithRosbag(path);
  ASSERT_TRUE(read.is_object());
  EXPECT_EQ(read["topics"]["/chatter"]["type"], "std_msgs/String");
  EXPECT_EQ(read["topics"]["/chatter"]["count"], 21);
  EXPECT_EQ(read["topics"]["/flag"]["type"], "std_msgs/Bool");
  EXPECT_EQ(read["topics"]["/flag"]["count"], 5);
  EXPECT_EQ(read["messages"], 26);
  EXPECT_TRUE(read["ordered"].get<bool>());
  EXPECT_GT(read["chunks"].get<int>(), 3);
  ASSERT_EQ(read["data"]["/chatter"].size(), 21u);
  EXPECT_EQ(read["data"]["/chatter"][0], "message 0");
  EXPECT_EQ(read["data"]["/chatter"][19], "message 19");
  EXPECT_EQ(read["data"]["/chatter"][20], "late");
  EXPECT_EQ(read["data"]["/flag"], json::parse("[true, false, true, false, true]"));
}

TEST(BagWriterTest, AnEmptyBagIsStillABag) {
  conchrc::testing::TempFolder folder;
  const std::filesystem::path path = folder.path() / "empty.bag";
  BagWriter bag(path.string());
  bag.Close();
  const json read = ReadWithRosbag(path);
  ASSERT_TRUE(read.is_object());
  EXPECT_EQ(read["messages"], 0);
}

TEST(BagWriterTest, AnUnfinishedBagLeavesNothingBehind) {
  conchrc::testing::TempFolder folder;
  const std::filesystem::path path = folder.path() / "run.bag";
  {
    BagWriter bag(path.string());
    Write(bag, bag.Connect(kChatter), {1, 0}, SerializedString("lost"));
  }
  EXPECT_FALSE(std::filesystem::exists(path));
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".partial"));
}

TEST(BagWriterTest, APathThatCannotHoldABagIsNamed) {
  conchrc::testing::TempFolder folder;
  try {
    BagWriter bag(folder.path().string());  // a folder
    FAIL() << "no error";
  } catch (const BagError& error) {
    EXPECT_NE(std::string(error.what()).find("not a regular file"), std::string::npos);
  }
  try {
    BagWriter bag((folder.path() / "missing" / "run.bag").string());
    FAIL() << "no error";
  } catch (const BagError& error) {
    EXPECT_NE(std::string(error.what()).find("missing/run.bag.partial: cannot create"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace conchrc::bridge
