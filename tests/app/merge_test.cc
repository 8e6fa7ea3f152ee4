#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "app/batch.h"
#include "app/merge_command.h"
#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "synthetic_run.h"
#include "temp_folder.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

void Synthetic(std::uint64_t seed, report::PlanningMode mode, report::RunRecorder& recorder) {
  testing::SyntheticRun(seed, mode, recorder);
}

BatchResult Batch(const fs::path& out, int runs, const std::string& shard,
                  const std::vector<report::PlanningMode>& modes,
                  const json& config = {{"objects", 3}}) {
  BatchOptions options;
  options.seed = 1;
  options.runs = runs;
  options.shard = shard;
  options.out = out.string();
  BatchSetup setup;
  setup.modes = modes;
  setup.config = config;
  setup.log = nullptr;
  return RunBatch(options, setup, Synthetic);
}

class MergeTest : public ::testing::TestWithParam<std::vector<report::PlanningMode>> {};

TEST_P(MergeTest, MergedShardsEqualOneFolderWithAllSeeds) {
  testing::TempFolder root;
  const BatchResult single = Batch(root / "single", 7, "", GetParam());
  std::vector<fs::path> shards;
  for (int i = 1; i <= 3; ++i) {
    shards.push_back(
        Batch(root / ("shard" + std::to_string(i)), 7, std::to_string(i) + "/3", GetParam())
            .folder);
  }
  fs::create_directories(root / "merged");
  const report::Summary merged =
      MergeRunFolders({shards[2], shards[0], shards[1]}, root / "merged", {{"merged_from", "x"}});
  EXPECT_EQ(merged.runs.size(), 7 * GetParam().size());
  EXPECT_EQ(testing::ReadFile(root / "merged" / "summary.json"),
            testing::ReadFile(single.folder / "summary.json"));
  for (const report::RunRecord& run : single.summary.runs) {
    EXPECT_EQ(testing::ReadFile(root / "merged" / run.events_file),
              testing::ReadFile(single.folder / run.events_file))
        << run.events_file;
  }
  EXPECT_EQ(testing::ReadFile(root / "merged" / "timeline.svg"),
            testing::ReadFile(single.folder / "timeline.svg"));
  const json manifest = report::ReadManifest(root / "merged" / "manifest.json");
  EXPECT_EQ(manifest["config"], (json{{"objects", 3}}));
  EXPECT_EQ(manifest["runs"].size(), merged.runs.size());
}

INSTANTIATE_TEST_SUITE_P(
    Modes, MergeTest,
    ::testing::Values(std::vector<report::PlanningMode>{report::PlanningMode::kConcurrent},
                      std::vector<report::PlanningMode>{report::PlanningMode::kConcurrent,
                                                        report::PlanningMode::kSequential}));

TEST(Merge, ASingleRunFolderMergesToo) {
  testing::TempFolder root;
  const BatchResult one = Batch(root / "one", 1, "", {report::PlanningMode::kConcurrent});
  fs::create_directories(root / "m");
  EXPECT_EQ(MergeRunFolders({one.folder}, root / "m", {}).runs.at(0).events_file, "events.jsonl");
  EXPECT_EQ(testing::ReadFile(root / "m" / "events.jsonl"),
            testing::ReadFile(one.folder / "events.jsonl"));
}

TEST(Merge, RefusesOverlappingOrDifferentOrBrokenFolders) {
  testing::TempFolder root;
  const fs::path a = Batch(root / "a", 4, "1/2", {report::PlanningMode::kConcurrent}).folder;
  const fs::path b =
      Batch(root / "b", 4, "1/2", {report::PlanningMode::kConcurrent}).folder;  // the same seeds
  const fs::path c =
      Batch(root / "c", 4, "2/2", {report::PlanningMode::kConcurrent}, {{"objects", 4}}).folder;
  fs::create_directories(root / "out");
  try {
    MergeRunFolders({a, b}, root / "out", {});
    FAIL() << "expected ReportFileError";
  } catch (const report::ReportFileError& error) {
    EXPECT_THAT(error.what(), HasSubstr("seed 1"));
  }
  EXPECT_FALSE(fs::exists(root / "out" / "summary.json"));
  try {
    MergeRunFolders({a, c}, root / "out", {});
    FAIL() << "expected ReportFileError";
  } catch (const report::ReportFileError& error) {
    EXPECT_THAT(error.what(), HasSubstr("config"));
  }
  EXPECT_THROW(MergeRunFolders({a}, a, {}), std::invalid_argument);
  EXPECT_THROW(MergeRunFolders({root / "nothing"}, root / "out", {}), std::invalid_argument);
  fs::remove(b / "events-1.jsonl");
  try {
    MergeRunFolders({b}, root / "out", {});
    FAIL() << "expected ReportFileError";
  } catch (const report::ReportFileError& error) {
    EXPECT_THAT(error.what(), HasSubstr("events-1.jsonl"));
  }
}

TEST(MergeCommand, MergesFromTheCommandLine) {
  testing::TempFolder root;
  const fs::path a = Batch(root / "a", 4, "1/2", {report::PlanningMode::kConcurrent}).folder;
  const fs::path b = Batch(root / "b", 4, "2/2", {report::PlanningMode::kConcurrent}).folder;
  CLI::App app;
  RegisterMergeCommand(app);
  const std::string out = (root / "m").string();
  ::testing::internal::CaptureStdout();
  app.parse("merge " + a.string() + " " + b.string() + " --out " + out, false);
  const std::string printed = ::testing::internal::GetCapturedStdout();
  EXPECT_THAT(printed, HasSubstr("Table I, concurrent mode: 4 run(s), seeds 1-4"));
  EXPECT_EQ(report::ReadSummaryRecords(root / "m" / "summary.json").size(), 4u);
  // --out inside the sources is refused before anything is deleted, even with --force.
  CLI::App again;
  RegisterMergeCommand(again);
  EXPECT_THROW(again.parse("merge " + a.string() + " --out " + a.string() + " --force", false),
               std::invalid_argument);
  EXPECT_TRUE(fs::exists(a / "summary.json"));
}

}  // namespace
}  // namespace conchrc::app
