#include "app/report/run_summary.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>

#include "app/report/action_intervals.h"
#include "app/report/event_log.h"
#include "temp_folder.h"

namespace conchrc::report {
namespace {

using nlohmann::json;

json Start(double t, const std::string& agent, const std::string& action) {
  return {{"t", t},         {"type", "action_started"},
          {"agent", agent}, {"action", action},
          {"graph", "g"},   {"arc", action},
          {"object", 0}};
}

json Finish(double t, const std::string& agent, const std::string& action, double duration,
            const std::string& result = "done") {
  return {{"t", t},         {"type", "action_finished"},
          {"agent", agent}, {"action", action},
          {"graph", "g"},   {"arc", action},
          {"object", 0},    {"result", result},
          {"reason", ""},   {"duration", duration}};
}

// A run scaled by `k` in time: Baxter's arms act 0-10 and 5-12 (union 12), the youBot 0-20 and
// 20-25 (that one failed), the operator 2-4 and 30-33 (5), the run ends at 40.
std::vector<json> Events(double k) {
  std::vector<json> events = {
      {{"t", 0.0},
       {"type", "run_started"},
       {"mode", "concurrent"},
       {"seed", 1},
       {"objects", json::array()}},
      Start(0, "baxter_right", "approach"),
      Start(0, "youbot_base", "move"),
      Start(2 * k, "operator", "gesture"),
      Finish(4 * k, "operator", "gesture", 2 * k),
      Start(5 * k, "baxter_left", "approach"),
      Finish(10 * k, "baxter_right", "approach", 10 * k),
      Finish(12 * k, "baxter_left", "approach", 7 * k),
      Finish(20 * k, "youbot_base", "move", 20 * k),
      Start(20 * k, "youbot_arm", "grasp"),
      {{"t", 25 * k},
       {"type", "fault"},
       {"kind", "grasp_failed"},
       {"agent", "youbot_arm"},
       {"object", 0}},
      Finish(25 * k, "youbot_arm", "grasp", 5 * k, "failed"),
      // A finish without its start begins `duration` earlier.
      Finish(33 * k, "operator", "put down", 3 * k),
      {{"t", 34 * k},
       {"type", "object_final"},
       {"object", 0},
       {"label", "faulty"},
       {"where", "faulty_box"},
       {"why", ""}},
      {{"t", 40 * k},
       {"type", "run_finished"},
       {"total", 40 * k},
       {"status", "completed"},
       {"reason", ""}},
  };
  return events;
}

std::array<std::array<double, 3>, 2> Modules(double k) {
  return {{{0.5 * k, 0.02 * k, 3.0 * k}, {0.4 * k, 0.01 * k, 2.0 * k}}};
}

TEST(ActionIntervals, PairsStartsAndFinishesAndUnitesOverlaps) {
  const std::vector<ActionBar> bars = ExtractActionBars(Events(1.0));
  ASSERT_EQ(bars.size(), 6u);
  EXPECT_DOUBLE_EQ(BusyTime(bars, [](const std::string& a) { return a.rfind("baxter", 0) == 0; }),
                   12.0);
  EXPECT_EQ(bars.back().action, "put down");
  EXPECT_DOUBLE_EQ(bars.back().start, 30.0);
  EXPECT_DOUBLE_EQ(RunEndTime(Events(1.0)), 40.0);
  // A start never acknowledged ends, unfinished, at the run's end.
  const std::vector<ActionBar> open = ExtractActionBars({Start(1, "operator", "check"),
                                                         {{"t", 9.0},
                                                          {"type", "run_finished"},
                                                          {"total", 9.0},
                                                          {"status", "stalled"},
                                                          {"reason", "no progress"}}});
  ASSERT_EQ(open.size(), 1u);
  EXPECT_EQ(open[0].result, "unfinished");
  EXPECT_DOUBLE_EQ(open[0].end, 9.0);
}

TEST(RunRecord, AccountsActionsFaultsAndObjectsFromTheEvents) {
  const RunRecord run = MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0));
  EXPECT_EQ(run.status, "completed");
  EXPECT_DOUBLE_EQ(run.makespan, 40.0);
  EXPECT_DOUBLE_EQ(run.baxter_actions, 12.0);
  EXPECT_DOUBLE_EQ(run.youbot_actions, 25.0);
  EXPECT_DOUBLE_EQ(run.human_actions, 5.0);
  EXPECT_EQ(run.actions_done, 5);
  EXPECT_EQ(run.actions_failed, 1);
  EXPECT_EQ(run.faults.at("grasp_failed"), 1);
  EXPECT_EQ(run.objects.at("faulty_box"), 1);
  // Total is the sum of the rows, as in the paper's Table I.
  EXPECT_DOUBLE_EQ(run.Total(Side::kBaxter), 0.5 + 0.02 + 3.0 + 12.0 + 5.0);
  EXPECT_DOUBLE_EQ(run.Total(Side::kYoubot), 0.4 + 0.01 + 2.0 + 25.0 + 5.0);
}

TEST(Summary, MeansSharesAndSampleDeviationsOverRuns) {
  std::vector<RunRecord> runs = {
      MakeRunRecord(2, PlanningMode::kConcurrent, Events(2.0), Modules(2.0)),
      MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0))};
  const Summary summary = ComputeSummary(runs);
  ASSERT_EQ(summary.modes.size(), 1u);
  EXPECT_EQ(summary.runs[0].seed, 1u);  // sorted
  const ModeStats& stats = summary.modes[0];
  EXPECT_EQ(stats.seeds, (std::vector<std::uint64_t>{1, 2}));
  EXPECT_EQ(stats.completed, 2);
  const double sqrt2 = std::sqrt(2.0);
  // Baxter actions: 12 and 24 s: mean 18, sample sd 12 / sqrt(2).
  const RowStats& baxter = stats.baxter.rows[static_cast<int>(Row::kRobotActions)];
  EXPECT_NEAR(baxter.mean, 18.0, 1e-9);
  EXPECT_NEAR(baxter.sd, 12.0 / sqrt2, 1e-9);
  const double total = 1.5 * (0.5 + 0.02 + 3.0 + 12.0 + 5.0);
  EXPECT_NEAR(stats.baxter.total.mean, total, 1e-9);
  EXPECT_NEAR(stats.baxter.total.sd, total / 1.5 / sqrt2, 1e-9);
  EXPECT_NEAR(baxter.share, 100.0 * 18.0 / total, 1e-9);
  EXPECT_NEAR(stats.baxter.rows[static_cast<int>(Row::kTaskPlanner)].mean, 0.03, 1e-9);
  EXPECT_NEAR(stats.youbot.rows[static_cast<int>(Row::kHumanActions)].mean, 7.5, 1e-9);
  double shares = 0.0;
  double sds = 0.0;
  for (const RowStats& row : stats.youbot.rows) {
    shares += row.share;
    sds += row.sd;
  }
  EXPECT_NEAR(shares, 100.0, 1e-9);
  EXPECT_NEAR(stats.youbot.sum_of_row_sd, sds, 1e-12);
  EXPECT_NEAR(stats.makespan.mean, 60.0, 1e-9);
  // One run: no deviation.
  EXPECT_EQ(ComputeSummary({runs[0]}).modes[0].baxter.total.sd, 0.0);
}

TEST(Summary, RefusesTwoRecordsOfOneRun) {
  const RunRecord run = MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0));
  EXPECT_THROW(ComputeSummary({run, run}), ReportFileError);
  RunRecord sequential = run;
  sequential.mode = PlanningMode::kSequential;
  EXPECT_EQ(ComputeSummary({run, sequential}).modes.size(), 2u);
}

TEST(Summary, ComparesConcurrentAndSequentialMakespans) {
  RunRecord concurrent = MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0));
  RunRecord sequential = MakeRunRecord(1, PlanningMode::kSequential, Events(2.5), Modules(1.0));
  const json summary = SummaryToJson(ComputeSummary({sequential, concurrent}));
  EXPECT_NEAR(summary["comparison"]["ratio"].get<double>(), 2.5, 1e-9);
  EXPECT_NEAR(summary["statistics"]["sequential"]["makespan"]["mean"].get<double>(), 100.0, 1e-9);
}

TEST(Summary, FileRoundTripGivesTheSameText) {
  testing::TempFolder folder;
  RunRecord run = MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0 / 3.0));
  run.events_file = "events.jsonl";
  const Summary summary = ComputeSummary({run});
  const std::string text = SummaryText(summary);
  std::FILE* file = std::fopen((folder / "summary.json").c_str(), "wb");
  std::fputs(text.c_str(), file);
  std::fclose(file);
  EXPECT_EQ(SummaryText(ComputeSummary(ReadSummaryRecords(folder / "summary.json"))), text);
}

TEST(RunRecord, FromJsonNamesTheMissingKey) {
  json value = MakeRunRecord(1, PlanningMode::kConcurrent, Events(1.0), Modules(1.0)).ToJson();
  value.erase("makespan");
  try {
    RunRecord::FromJson(value, "summary.json: runs[0]");
    FAIL();
  } catch (const ReportFileError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("`makespan`"));
    EXPECT_THAT(error.what(), ::testing::HasSubstr("runs[0]"));
  }
}

TEST(RunRecord, AnUnknownModeIsNamedNotTakenAsAnotherMode) {
  json value = MakeRunRecord(1, PlanningMode::kSequential, Events(1.0), Modules(1.0)).ToJson();
  EXPECT_EQ(value["mode"], "sequential");
  EXPECT_EQ(RunRecord::FromJson(value, "summary.json: runs[0]").mode, PlanningMode::kSequential);
  value["mode"] = "parallel";
  try {
    RunRecord::FromJson(value, "summary.json: runs[0]");
    FAIL();
  } catch (const ReportFileError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("runs[0]"));
    EXPECT_THAT(error.what(),
                ::testing::HasSubstr("mode: expected concurrent or sequential, got 'parallel'"));
  }
}

TEST(PlanningMode, NamesReadBackAsTheirModes) {
  for (const PlanningMode mode : {PlanningMode::kConcurrent, PlanningMode::kSequential}) {
    EXPECT_EQ(ParsePlanningMode(ToString(mode)), mode);
  }
  EXPECT_FALSE(ParsePlanningMode("both").has_value());
  EXPECT_FALSE(ParsePlanningMode("Concurrent").has_value());
  EXPECT_FALSE(ParsePlanningMode("").has_value());
}

}  // namespace
}  // namespace conchrc::report
