// `conchrc bench`'s shared parts: the human-readable table from the JSON objects, the option
// helpers (--only, --repetitions' default) and the scratch folder and file helpers.
#include "app/bench/bench_report.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/bench/bench_options.h"
#include "app/bench/measurement.h"

namespace conchrc::app::bench {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;
using ::testing::Not;
using ::testing::StartsWith;

TEST(BenchReport, NumberFormatsOrDashes) {
  const json object = {{"ms", 0.123456}, {"name", "x"}};
  EXPECT_EQ(Number(object, "ms", "%.4f"), "0.1235");
  EXPECT_EQ(Number(object, "name", "%.4f"), "-");     // not a number
  EXPECT_EQ(Number(object, "missing", "%.4f"), "-");  // a figure a missing reference did not give
}

TEST(BenchReport, TableHasOneRowPerFigureInOrder) {
  const std::vector<json> results = {
      {{"benchmark", "machine"},
       {"cpus", 2},
       {"cpu_model", "Test CPU"},
       {"load_average_1min", 1.5},
       {"date_utc", "2026-12-17T13:00:00Z"},
       {"mujoco_version", 222}},
      {{"benchmark", "physics_loop"},
       {"twin_ms_per_step", 0.5},
       {"testspeed_ms_per_step", 0.25},
       {"ratio", 2.0},
       {"bare_in_process_ms_per_step", 0.4},
       {"ratio_vs_bare_in_process", 1.25},
       {"reference", "mujoco-testspeed"}},
      {{"benchmark", "render"},
       {"width", 160},
       {"height", 120},
       {"twin_fps", 30.0},
       {"reference", "missing: mujoco-record not found; twin figures only"}},
      {{"benchmark", "memory"}, {"peak_rss_mib", 338.06}},
      {{"benchmark", "planning_scaling"},
       {"nodes", 1002},
       {"load_ms", 1.5},
       {"event_us", 2.25},
       {"suggest8_us", 3.0}}};
  const std::string table = FormatTable(results);
  const std::string rule(84, '-');
  EXPECT_THAT(table, StartsWith("\nbenchmark                      twin                   "
                                "reference              ratio   \n" +
                                rule + "\n"));
  EXPECT_THAT(table, HasSubstr("machine: 2 CPUs, Test CPU, load 1.5, 2026-12-17T13:00:00Z, "
                               "MuJoCo 222\n"));
  EXPECT_THAT(table, HasSubstr("physics loop [ms/step]         0.5000                 "
                               "0.2500 testspeed       2.000   \n"));
  EXPECT_THAT(table, HasSubstr("  vs bare mj_step in process   0.5000                 "
                               "0.4000                 1.250   \n"));
  // a missing reference: dashes for its figures, and its text under the rows
  EXPECT_THAT(table, HasSubstr("render 160x120 [fps]           30.00                  "
                               "- mujoco-record        -       \n"));
  EXPECT_THAT(table, HasSubstr("\n  missing: mujoco-record not found; twin figures only\n"));
  EXPECT_THAT(table, HasSubstr("peak RSS, conchrc run [MiB]    338.1"));
  EXPECT_THAT(table, HasSubstr("planning 1002 nodes [ms/us/us] 1.50 / 2.25 / 3.00"));
  EXPECT_LT(table.find("machine:"), table.find("physics loop"));
  EXPECT_LT(table.find("physics loop"), table.find("render 160x120"));
  EXPECT_LT(table.find("render 160x120"), table.find("peak RSS"));
  // the physics object's reference is not missing: no line for it
  EXPECT_THAT(table, Not(HasSubstr("  mujoco-testspeed\n")));
}

TEST(BenchOptions, OnlySelectsAndRepetitionsDefault) {
  BenchOptions options;
  for (const std::string& name : BenchmarkNames()) EXPECT_TRUE(Selected(options, name));
  options.only = {"render", "planning"};
  EXPECT_TRUE(Selected(options, "render"));
  EXPECT_TRUE(Selected(options, "planning"));
  EXPECT_FALSE(Selected(options, "physics"));
  EXPECT_EQ(BenchmarkNames(),
            (std::vector<std::string>{"physics", "render", "memory", "scenario", "planning"}));

  EXPECT_EQ(Repetitions(options), 3);
  options.quick = true;
  EXPECT_EQ(Repetitions(options), 1);
  options.repetitions = 5;
  EXPECT_EQ(Repetitions(options), 5);
}

TEST(BenchMeasurement, ScratchDirIsRemovedAndTailCuts) {
  fs::path kept;
  {
    const ScratchDir first;
    const ScratchDir second;
    EXPECT_NE(first.path(), second.path());
    ASSERT_TRUE(fs::is_directory(first.path()));
    EXPECT_TRUE(fs::is_empty(first.path()));
    kept = first.path();
    WriteFile(kept / "err.txt", std::string(10, 'a') + "0123456789");
    EXPECT_EQ(ReadFile(kept / "err.txt"), "aaaaaaaaaa0123456789");
    EXPECT_EQ(Tail(kept / "err.txt", 4), "...6789");
    EXPECT_EQ(Tail(kept / "err.txt", 100), "aaaaaaaaaa0123456789");
    EXPECT_EQ(Tail(kept / "none.txt"), "");
    EXPECT_THROW(ReadFile(kept / "none.txt"), std::runtime_error);
    EXPECT_THROW(WriteFile(kept / "no" / "such" / "folder.txt", "x"), std::runtime_error);
  }
  EXPECT_FALSE(fs::exists(kept));  // removed with what it held
}

}  // namespace
}  // namespace conchrc::app::bench
