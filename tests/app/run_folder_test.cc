#include "app/report/run_folder.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "temp_folder.h"

namespace conchrc::report {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

TEST(PrepareRunFolder, CreatesTimestampedFoldersWithoutCollisions) {
  testing::TempFolder root;
  // 2026-12-13 18:30:05 UTC.
  const auto now = std::chrono::system_clock::from_time_t(1797186605);
  const fs::path first = PrepareRunFolder("", false, now, root.path());
  EXPECT_EQ(first, root / "20261213-183005");
  EXPECT_TRUE(fs::is_directory(first));
  EXPECT_EQ(PrepareRunFolder("", false, now, root.path()), root / "20261213-183005-2");
}

TEST(PrepareRunFolder, RefusesANonEmptyFolderUnlessForced) {
  testing::TempFolder root;
  const fs::path out = root / "a" / "b";
  EXPECT_EQ(PrepareRunFolder(out.string(), false), out);  // created with its parents
  EXPECT_EQ(PrepareRunFolder(out.string(), false), out);  // empty: fine
  std::ofstream(out / "summary.json") << "{}";
  std::ofstream(out / "events-3.jsonl") << "";
  std::ofstream(out / "events-4.jsonl.partial") << "";
  std::ofstream(out / "notes.txt") << "mine";
  fs::create_directories(out / "seed-2");
  std::ofstream(out / "seed-2.log") << "";
  fs::create_directories(out / "graphs");
  try {
    PrepareRunFolder(out.string(), false);
    FAIL() << "expected RunFolderError";
  } catch (const RunFolderError& error) {
    EXPECT_THAT(error.what(), HasSubstr("--out"));
    EXPECT_THAT(error.what(), HasSubstr("--force"));
  }
  EXPECT_TRUE(fs::exists(out / "summary.json"));  // nothing touched
  PrepareRunFolder(out.string(), true);
  for (const char* gone : {"summary.json", "events-3.jsonl", "events-4.jsonl.partial", "seed-2",
                           "seed-2.log", "graphs"}) {
    EXPECT_FALSE(fs::exists(out / gone)) << gone;
  }
  EXPECT_TRUE(fs::exists(out / "notes.txt"));  // not a run output: left alone
  std::ofstream(root / "file") << "";
  EXPECT_THROW(PrepareRunFolder((root / "file").string(), true), RunFolderError);
}

TEST(EventsFileName, FollowsTheRunFolderLayout) {
  EXPECT_EQ(EventsFileName(PlanningMode::kConcurrent, 3, false, false), "events.jsonl");
  EXPECT_EQ(EventsFileName(PlanningMode::kConcurrent, 3, true, false), "events-3.jsonl");
  EXPECT_EQ(EventsFileName(PlanningMode::kSequential, 3, false, true), "events-sequential.jsonl");
  EXPECT_EQ(EventsFileName(PlanningMode::kSequential, 3, true, true), "events-sequential-3.jsonl");
}

TEST(WriteFileAtomically, LeavesOnlyTheFinalFile) {
  testing::TempFolder root;
  WriteFileAtomically(root / "x.json", "{}\n");
  EXPECT_EQ(testing::ReadFile(root / "x.json"), "{}\n");
  EXPECT_FALSE(fs::exists(root / "x.json.partial"));
  EXPECT_THROW(WriteFileAtomically(root / "no" / "x.json", ""), std::runtime_error);
}

}  // namespace
}  // namespace conchrc::report
