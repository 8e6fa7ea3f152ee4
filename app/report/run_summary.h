// Per-run accounting in the layout of the paper's Table I, and the statistics over runs.
//
// Table I (ConcHRC paper, Section V) has one sub-table per robot: Task Representation, Task
// Planner, Simulator (measured wall-clock CPU seconds of those modules), robot actions and human
// actions (here: simulated seconds), and Total. The paper's Total is the sum of the rows
// (youBot: 0.43 + 0.02 + 2.74 + 268 + 39 = 310.19) and so is ours. Definitions:
// - Baxter actions: time during which baxter_left or baxter_right acted (union of their
//   action intervals: two arms moving at once count once); youBot actions likewise for
//   youbot_base and youbot_arm.
// - Human actions: time during which the operator acted, the same figure in both sub-tables, as
//   in the paper (39.00 s, std. dev. 6.00 in both).
// - Avg. time [s]: mean over runs; Avg. time [%]: mean of the row / mean of Total x 100 (so the
//   rows add up to 100); Std. dev.: sample standard deviation over runs (n - 1; 0 for one run).
//   Total's std. dev. is that of the per-run totals; the paper's Total std. dev. is the sum of
//   its row std. devs (0.01 + 0.003 + 0.24 + 5 + 6 = 11.253), reported beside it for comparison.
//
// summary.json keeps one record per (mode, seed) run and the statistics are always recomputed
// from those records, sorted by (mode, seed), after the records went through their JSON text:
// so the summary of K merged shard folders is byte-identical to that of one folder with all
// seeds.
#ifndef CONCHRC_APP_REPORT_RUN_SUMMARY_H_
#define CONCHRC_APP_REPORT_RUN_SUMMARY_H_

#include <array>
#include <cstdint>
#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "app/report/planning_mode.h"

namespace conchrc::report {

enum class Side { kBaxter = 0, kYoubot = 1 };
enum class Module { kTaskRepresentation = 0, kTaskPlanner = 1, kSimulator = 2 };

// Table I's rows of one sub-table, in the paper's order.
inline constexpr int kRows = 5;
enum class Row { kTaskRepresentation = 0, kTaskPlanner, kSimulator, kRobotActions, kHumanActions };

std::string SideKey(Side side);            // "baxter", "youbot"
std::string RowLabel(Side side, Row row);  // "Task Representation", ..., "youBot actions"

// Decimals of every float in summary.json (module times are often below a millisecond).
inline constexpr int kSummaryDecimals = 9;

// One run (one seed in one mode).
struct RunRecord {
  std::uint64_t seed = 0;
  PlanningMode mode = PlanningMode::kConcurrent;
  std::string status;  // run_finished's status ("completed", "stalled"), or "unfinished"
  std::string reason;
  double makespan = 0.0;  // run_finished's total (simulated s), else the last event's time
  // Measured module seconds [side][module].
  std::array<std::array<double, 3>, 2> module_seconds{};
  double baxter_actions = 0.0;  // simulated s, see the file comment
  double youbot_actions = 0.0;
  double human_actions = 0.0;
  int actions_done = 0;
  int actions_failed = 0;
  std::map<std::string, int> objects;  // object_final `where` -> count
  std::map<std::string, int> faults;   // fault `kind` -> count
  std::string events_file;             // relative to the run folder
  std::string model_hash;

  // Row values of one side's sub-table and their sum (Total).
  std::array<double, kRows> Rows(Side side) const;
  double Total(Side side) const;

  nlohmann::json ToJson() const;
  // Throws ReportFileError naming `context` and the key when a key is missing or mistyped.
  static RunRecord FromJson(const nlohmann::json& value, const std::string& context);
};

// Builds a run's record from its events and measured module times.
RunRecord MakeRunRecord(std::uint64_t seed, PlanningMode mode,
                        const std::vector<nlohmann::json>& events,
                        const std::array<std::array<double, 3>, 2>& module_seconds);

struct RowStats {
  double mean = 0.0;
  double share = 0.0;  // percent of the mean Total
  double sd = 0.0;
};

struct SideTable {
  std::array<RowStats, kRows> rows{};
  RowStats total;
  double sum_of_row_sd = 0.0;  // the paper's Total std. dev. convention
};

struct ModeStats {
  PlanningMode mode = PlanningMode::kConcurrent;
  std::vector<std::uint64_t> seeds;
  int completed = 0;  // runs whose status is "completed"
  SideTable baxter;
  SideTable youbot;
  RowStats makespan;  // share unused
};

struct Summary {
  std::vector<RunRecord> runs;   // sorted by (mode, seed)
  std::vector<ModeStats> modes;  // in PlanningMode order
  const ModeStats* Find(PlanningMode mode) const;
};

// Sorts the records, normalises them through their JSON text and computes the statistics.
// Throws ReportFileError when two records have the same (mode, seed) (two folders holding the
// same run cannot be merged).
Summary ComputeSummary(std::vector<RunRecord> records);

// summary.json: {"format": "conchrc-summary/1", "runs": [...], "statistics": {...}}.
nlohmann::json SummaryToJson(const Summary& summary);
std::string SummaryText(const Summary& summary);  // FormatJson(SummaryToJson, indent 2)

// Reads summary.json's run records (the statistics are recomputed, never trusted). Throws
// ReportFileError naming the file on bad input.
std::vector<RunRecord> ReadSummaryRecords(const std::filesystem::path& path);

// Mean and sample standard deviation (0 for fewer than two values).
RowStats MeanAndSd(const std::vector<double>& values);

}  // namespace conchrc::report

#endif  // CONCHRC_APP_REPORT_RUN_SUMMARY_H_
