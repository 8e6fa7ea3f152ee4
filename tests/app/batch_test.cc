#include "app/batch.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>

#include "app/report/event_log.h"
#include "app/report/manifest.h"
#include "synthetic_run.h"
#include "temp_folder.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

void Synthetic(std::uint64_t seed, report::PlanningMode mode, report::RunRecorder& recorder) {
  testing::SyntheticRun(seed, mode, recorder);
}

TEST(ParseShard, AcceptsIOfK) {
  const Shard shard = ParseShard("2/3");
  EXPECT_EQ(shard.index, 2);
  EXPECT_EQ(shard.count, 3);
  EXPECT_EQ(ParseShard("1/1").count, 1);
}

TEST(ParseShard, RejectsBadShardsNamingTheFlag) {
  for (const char* text : {"0/3", "4/3", "x/y", "3", "1/0", "-1/3", "1/3x", "", "/", "1/ 3"}) {
    try {
      ParseShard(text);
      ADD_FAILURE() << "accepted " << text;
    } catch (const std::invalid_argument& error) {  // BatchOptionError is one
      EXPECT_THAT(error.what(), HasSubstr("--shard")) << text;
      EXPECT_NE(dynamic_cast<const BatchOptionError*>(&error), nullptr);
    }
  }
}

TEST(BatchSeeds, ContiguousShardsPartitionTheSeedRange) {
  BatchOptions options;
  options.seed = 5;
  options.runs = 10;
  const std::vector<std::uint64_t> all = BatchSeeds(options);
  ASSERT_EQ(all.size(), 10u);
  EXPECT_EQ(all.front(), 5u);
  EXPECT_EQ(all.back(), 14u);
  std::vector<std::vector<std::uint64_t>> shards;
  std::vector<std::uint64_t> joined;
  for (int i = 1; i <= 3; ++i) {
    options.shard = std::to_string(i) + "/3";
    shards.push_back(BatchSeeds(options));
    joined.insert(joined.end(), shards.back().begin(), shards.back().end());
  }
  EXPECT_EQ(shards[0], (std::vector<std::uint64_t>{5, 6, 7, 8}));
  EXPECT_EQ(shards[1], (std::vector<std::uint64_t>{9, 10, 11}));
  EXPECT_EQ(shards[2], (std::vector<std::uint64_t>{12, 13, 14}));
  EXPECT_EQ(joined, all);
}

TEST(BatchSeeds, RejectsBadFlagsNamingThem) {
  const auto message = [](BatchOptions options) -> std::string {
    try {
      BatchSeeds(options);
    } catch (const BatchOptionError& error) {
      return error.what();
    }
    return "accepted";
  };
  BatchOptions options;
  options.runs = 0;
  EXPECT_THAT(message(options), HasSubstr("--runs"));
  options.runs = 3;
  options.jobs = 0;
  EXPECT_THAT(message(options), HasSubstr("--jobs"));
  options.jobs = 1;
  options.shard = "4/5";  // more shards than seeds: shard 4 is empty
  EXPECT_THAT(message(options), HasSubstr("--shard"));
  options.shard = "";
  options.seed = std::numeric_limits<std::uint64_t>::max();
  EXPECT_THAT(message(options), HasSubstr("--seed"));
}

TEST(ChildArguments, ReplacesTheBatchFlags) {
  const std::vector<std::string> arguments = {"run",      "--mode",  "both",    "--runs",     "8",
                                              "--jobs=4", "--shard", "1/2",     "--seed",     "3",
                                              "--out",    "x",       "--force", "--objects=2"};
  EXPECT_EQ(ChildArguments(arguments, 7, "x/seed-7"),
            (std::vector<std::string>{"run", "--mode", "both", "--objects=2", "--runs", "1",
                                      "--seed", "7", "--out", "x/seed-7"}));
}

TEST(AddBatchOptions, ParsesTheFlags) {
  CLI::App app;
  BatchOptions options;
  AddBatchOptions(&app, &options);
  app.parse("--seed 9 --runs 12 --jobs 3 --shard 2/4 --out d --force", false);
  EXPECT_EQ(options.seed, 9u);
  EXPECT_EQ(options.runs, 12);
  EXPECT_EQ(options.jobs, 3);
  EXPECT_EQ(options.shard, "2/4");
  EXPECT_EQ(options.out, "d");
  EXPECT_TRUE(options.force);
}

TEST(RunBatch, InProcessRunsWriteTheRunFolderDeterministically) {
  testing::TempFolder root;
  BatchOptions options;
  options.seed = 2;
  options.runs = 3;
  BatchSetup setup;
  setup.modes = {report::PlanningMode::kConcurrent, report::PlanningMode::kSequential};
  setup.log = nullptr;
  options.out = (root / "a").string();
  const BatchResult a = RunBatch(options, setup, Synthetic);
  options.out = (root / "b").string();
  const BatchResult b = RunBatch(options, setup, Synthetic);
  ASSERT_EQ(a.summary.runs.size(), 6u);
  for (const char* file : {"summary.json", "manifest.json", "timeline.svg",
                           "events-concurrent-2.jsonl", "events-sequential-4.jsonl"}) {
    EXPECT_TRUE(fs::exists(a.folder / file)) << file;
  }
  for (const report::RunRecord& run : a.summary.runs) {
    EXPECT_EQ(testing::ReadFile(a.folder / run.events_file),
              testing::ReadFile(b.folder / run.events_file));
    EXPECT_EQ(run.status, "completed");
  }
  EXPECT_EQ(testing::ReadFile(a.folder / "summary.json"),
            testing::ReadFile(b.folder / "summary.json"));
  // The synthetic sequential run is longer, as the real one must be.
  EXPECT_GT(a.summary.Find(report::PlanningMode::kSequential)->makespan.mean,
            a.summary.Find(report::PlanningMode::kConcurrent)->makespan.mean);
  // A single run is `events.jsonl`.
  options.runs = 1;
  options.out = (root / "c").string();
  setup.modes = {report::PlanningMode::kConcurrent};
  EXPECT_EQ(RunBatch(options, setup, Synthetic).summary.runs[0].events_file, "events.jsonl");
  // The folder is not reused without --force.
  EXPECT_THROW(RunBatch(options, setup, Synthetic), std::invalid_argument);
}

TEST(RunBatch, AFailingRunLeavesNoSummary) {
  testing::TempFolder root;
  BatchOptions options;
  options.out = (root / "a").string();
  BatchSetup setup;
  setup.log = nullptr;
  EXPECT_THROW(RunBatch(options, setup,
                        [](std::uint64_t, report::PlanningMode, report::RunRecorder& recorder) {
                          recorder.Event({{"t", 0.0}, {"type", "note"}});
                          throw std::runtime_error("scenario failed");
                        }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(root / "a" / "summary.json"));
  EXPECT_FALSE(fs::exists(root / "a" / "events.jsonl"));
  EXPECT_TRUE(fs::exists(root / "a" / "events.jsonl.partial"));
}

TEST(RunBatch, ParallelChildProcessesGiveTheSameSummaryAsOneProcess) {
  testing::TempFolder root;
  BatchSetup setup;
  setup.modes = {report::PlanningMode::kConcurrent, report::PlanningMode::kSequential};
  setup.config = {{"mode", "both"}, {"objects", 3}};
  setup.log = nullptr;
  BatchOptions options;
  options.seed = 11;
  options.runs = 5;
  options.out = (root / "serial").string();
  const BatchResult serial = RunBatch(options, setup, Synthetic);

  options.jobs = 2;
  options.out = (root / "parallel").string();
  setup.executable = CONCHRC_BATCH_CHILD;
  setup.arguments = {"--mode", "both",   "--runs", "5",     "--jobs",
                     "2",      "--seed", "11",     "--out", options.out};
  const BatchResult parallel = RunBatch(options, setup, Synthetic);
  EXPECT_EQ(testing::ReadFile(parallel.folder / "summary.json"),
            testing::ReadFile(serial.folder / "summary.json"));
  for (const report::RunRecord& run : serial.summary.runs) {
    EXPECT_EQ(testing::ReadFile(parallel.folder / run.events_file),
              testing::ReadFile(serial.folder / run.events_file));
  }
  EXPECT_TRUE(fs::is_directory(parallel.folder / "seed-13"));
  EXPECT_TRUE(fs::exists(parallel.folder / "seed-13.log"));
  EXPECT_EQ(report::ReadManifest(parallel.folder / "manifest.json")["batch"]["jobs"], 2);
}

TEST(RunBatch, FailedChildrenAreReportedAndNothingIsMerged) {
  testing::TempFolder root;
  BatchSetup setup;
  setup.log = nullptr;
  setup.executable = CONCHRC_BATCH_CHILD;
  setup.arguments = {"--mode", "bogus"};  // every child rejects it: exit code 2
  BatchOptions options;
  options.runs = 2;
  options.jobs = 2;
  options.out = (root / "p").string();
  try {
    RunBatch(options, setup, Synthetic);
    FAIL() << "expected BatchOptionError";
  } catch (const BatchOptionError& error) {
    EXPECT_THAT(error.what(), HasSubstr("seed 1 exited with 2"));
    EXPECT_THAT(error.what(), HasSubstr("seed-2.log"));
  }
  EXPECT_FALSE(fs::exists(root / "p" / "summary.json"));
}

}  // namespace
}  // namespace conchrc::app
