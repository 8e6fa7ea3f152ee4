#include "app/report/event_log.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

#include "synthetic_run.h"
#include "temp_folder.h"

namespace conchrc::report {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;
namespace fs = std::filesystem;

TEST(FormatJson, SortsKeysAndPrintsFixedDecimals) {
  const json value = {{"b", 1}, {"a", 0.5}, {"c", {true, nullptr, "x\"y"}}, {"B", -2}};
  EXPECT_EQ(FormatJson(value), R"({"B":-2,"a":0.500000,"b":1,"c":[true,null,"x\"y"]})");
  EXPECT_EQ(FormatJson(json(1.0 / 3.0), -1, 3), "0.333");
  EXPECT_EQ(FormatJson(json(-1e-9)), "0.000000");  // one spelling of zero
  EXPECT_EQ(FormatJson(json(std::numeric_limits<double>::quiet_NaN())), "null");
  EXPECT_EQ(FormatJson(json(std::uint64_t{18446744073709551615ULL})), "18446744073709551615");
}

TEST(FormatJson, IndentsOneMemberPerLine) {
  EXPECT_EQ(FormatJson(json{{"a", {1, 2}}, {"b", json::object()}}, 2),
            "{\n  \"a\": [\n    1,\n    2\n  ],\n  \"b\": {}\n}");
}

TEST(ValidateEvent, NamesTheMissingKey) {
  EXPECT_EQ(
      ValidateEvent(
          {{"t", 1.0}, {"type", "graph"}, {"graph", "g"}, {"kind", "node_met"}, {"name", "n"}}),
      "");
  EXPECT_THAT(ValidateEvent({{"t", 1.0}, {"type", "fault"}, {"kind", "dropped"}, {"agent", "x"}}),
              HasSubstr("`object`"));
  EXPECT_THAT(ValidateEvent({{"type", "fault"}}), HasSubstr("`t`"));
  EXPECT_THAT(ValidateEvent({{"t", 0.0}}), HasSubstr("`type`"));
  EXPECT_THAT(ValidateEvent(json::array()), HasSubstr("object"));
  // Types the schema does not list need only t and type.
  EXPECT_EQ(ValidateEvent({{"t", 0.0}, {"type", "assignment"}}), "");
}

void WriteLog(const fs::path& path, const std::vector<json>& events) {
  EventLogWriter writer(path);
  for (const json& event : events) writer.Write(event);
  writer.Close();
}

TEST(EventLogWriter, IdenticalEventsGiveByteIdenticalFiles) {
  testing::TempFolder folder;
  const std::vector<json> events = testing::SyntheticEvents(7, "concurrent");
  WriteLog(folder / "a.jsonl", events);
  // The same events built again (another insertion order of keys makes no difference).
  std::vector<json> again = testing::SyntheticEvents(7, "concurrent");
  WriteLog(folder / "b.jsonl", again);
  const std::string a = testing::ReadFile(folder / "a.jsonl");
  EXPECT_EQ(a, testing::ReadFile(folder / "b.jsonl"));
  EXPECT_NE(a, "");
  // Another seed gives another file.
  WriteLog(folder / "c.jsonl", testing::SyntheticEvents(8, "concurrent"));
  EXPECT_NE(a, testing::ReadFile(folder / "c.jsonl"));
}

TEST(EventLogWriter, WritesSortedKeysAndSixDecimalTimes) {
  testing::TempFolder folder;
  WriteLog(folder / "e.jsonl", {{{"type", "run_finished"},
                                 {"t", 12.5},
                                 {"total", 12.5},
                                 {"status", "completed"},
                                 {"reason", ""}}});
  EXPECT_EQ(testing::ReadFile(folder / "e.jsonl"),
            "{\"reason\":\"\",\"status\":\"completed\",\"t\":12.500000,\"total\":12.500000,"
            "\"type\":\"run_finished\"}\n");
}

TEST(EventLogWriter, NeverShowsAHalfWrittenFileUnderTheFinalName) {
  testing::TempFolder folder;
  const fs::path path = folder / "events.jsonl";
  const fs::path partial = folder / "events.jsonl.partial";
  {
    EventLogWriter writer(path);
    writer.Write({{"t", 0.0}, {"type", "note"}});
    EXPECT_FALSE(fs::exists(path));
    // Flushed per line: what was written is readable while the run goes on.
    EXPECT_EQ(testing::ReadFile(partial), "{\"t\":0.000000,\"type\":\"note\"}\n");
    writer.Write({{"t", 1.0}, {"type", "note"}});
    writer.Close();
    EXPECT_TRUE(fs::exists(path));
    EXPECT_FALSE(fs::exists(partial));
    writer.Close();  // a no-op
  }
  // A writer destroyed without Close (the run threw) leaves only the .partial file.
  const fs::path other = folder / "crashed.jsonl";
  {
    EventLogWriter writer(other);
    writer.Write({{"t", 0.0}, {"type", "note"}});
  }
  EXPECT_FALSE(fs::exists(other));
  EXPECT_TRUE(fs::exists(folder / "crashed.jsonl.partial"));
}

TEST(EventLogWriterDeathTest, AbortsOnAnInvalidOrOutOfOrderEvent) {
  testing::TempFolder folder;
  EXPECT_DEATH(
      {
        EventLogWriter writer(folder / "x.jsonl");
        writer.Write({{"t", 0.0}, {"type", "fault"}});
      },
      "needs the key");
  EXPECT_DEATH(
      {
        EventLogWriter writer(folder / "y.jsonl");
        writer.Write({{"t", 2.0}, {"type", "note"}});
        writer.Write({{"t", 1.0}, {"type", "note"}});
      },
      "out of time order");
}

TEST(EventLogWriter, ThrowsWhenTheFileCannotBeCreated) {
  testing::TempFolder folder;
  EXPECT_THROW(EventLogWriter(folder / "missing" / "e.jsonl"), std::runtime_error);
}

TEST(ReadEventLog, RoundTripsAndNamesTheBadLine) {
  testing::TempFolder folder;
  const std::vector<json> events = testing::SyntheticEvents(3, "sequential");
  WriteLog(folder / "e.jsonl", events);
  const std::vector<json> read = ReadEventLog(folder / "e.jsonl");
  ASSERT_EQ(read.size(), events.size());
  EXPECT_EQ(FormatJson(read.front()), FormatJson(events.front()));
  EXPECT_EQ(FormatJson(read.back()), FormatJson(events.back()));

  std::ofstream(folder / "bad.jsonl") << "{\"t\":0,\"type\":\"note\"}\n{\"t\":1,\n";
  try {
    ReadEventLog(folder / "bad.jsonl");
    FAIL() << "expected ReportFileError";
  } catch (const ReportFileError& error) {
    EXPECT_THAT(error.what(), HasSubstr("bad.jsonl:2"));
  }
  std::ofstream(folder / "keys.jsonl") << "{\"t\":0,\"type\":\"fault\"}\n";
  EXPECT_THROW(ReadEventLog(folder / "keys.jsonl"), ReportFileError);
  EXPECT_THROW(ReadEventLog(folder / "none.jsonl"), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::report
