#include "app/report/run_summary.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <tuple>
#include <utility>

#include "app/report/action_intervals.h"
#include "app/report/event_log.h"

namespace conchrc::report {
namespace {

using nlohmann::json;

constexpr std::array<const char*, 3> kModuleKeys = {"task_representation", "task_planner",
                                                    "simulator"};

bool IsBaxter(const std::string& agent) { return agent.rfind("baxter", 0) == 0; }
bool IsYoubot(const std::string& agent) { return agent.rfind("youbot", 0) == 0; }
bool IsOperator(const std::string& agent) { return agent == "operator"; }

template <typename T>
T Get(const json& value, const char* key, const std::string& context) {
  const auto it = value.find(key);
  if (it == value.end()) throw ReportFileError(context + ": missing key `" + key + "`");
  try {
    return it->get<T>();
  } catch (const json::exception&) {
    throw ReportFileError(context + ": key `" + key + "` has the wrong type");
  }
}

json StatsJson(const RowStats& stats) {
  return {{"mean", stats.mean}, {"share", stats.share}, {"sd", stats.sd}};
}

json SideJson(Side side, const SideTable& table) {
  json rows = json::array();
  for (int r = 0; r < kRows; ++r) {
    json row = StatsJson(table.rows[r]);
    row["row"] = RowLabel(side, static_cast<Row>(r));
    rows.push_back(std::move(row));
  }
  return {
      {"rows", rows}, {"total", StatsJson(table.total)}, {"sum_of_row_sd", table.sum_of_row_sd}};
}

SideTable MakeSideTable(const std::vector<RunRecord>& runs, Side side) {
  SideTable table;
  std::vector<double> totals;
  std::array<std::vector<double>, kRows> values;
  for (const RunRecord& run : runs) {
    const auto rows = run.Rows(side);
    for (int r = 0; r < kRows; ++r) values[r].push_back(rows[r]);
    totals.push_back(run.Total(side));
  }
  table.total = MeanAndSd(totals);
  table.total.share = 100.0;
  for (int r = 0; r < kRows; ++r) {
    table.rows[r] = MeanAndSd(values[r]);
    table.rows[r].share =
        table.total.mean > 0.0 ? 100.0 * table.rows[r].mean / table.total.mean : 0.0;
    table.sum_of_row_sd += table.rows[r].sd;
  }
  return table;
}

}  // namespace

std::string SideKey(Side side) { return side == Side::kBaxter ? "baxter" : "youbot"; }

std::string RowLabel(Side side, Row row) {
  switch (row) {
    case Row::kTaskRepresentation:
      return "Task Representation";
    case Row::kTaskPlanner:
      return "Task Planner";
    case Row::kSimulator:
      return "Simulator";
    case Row::kRobotActions:
      return side == Side::kBaxter ? "Baxter actions" : "youBot actions";
    case Row::kHumanActions:
      return "Human actions";
  }
  return "";
}

std::array<double, kRows> RunRecord::Rows(Side side) const {
  const auto& modules = module_seconds[static_cast<int>(side)];
  return {modules[0], modules[1], modules[2],
          side == Side::kBaxter ? baxter_actions : youbot_actions, human_actions};
}

double RunRecord::Total(Side side) const {
  double total = 0.0;
  for (double value : Rows(side)) total += value;
  return total;
}

json RunRecord::ToJson() const {
  json modules = json::object();
  for (Side side : {Side::kBaxter, Side::kYoubot}) {
    json entry = json::object();
    for (int m = 0; m < 3; ++m) entry[kModuleKeys[m]] = module_seconds[static_cast<int>(side)][m];
    modules[SideKey(side)] = std::move(entry);
  }
  return {{"seed", seed},
          {"mode", ToString(mode)},
          {"status", status},
          {"reason", reason},
          {"makespan", makespan},
          {"modules", modules},
          {"actions",
           {{"baxter", baxter_actions}, {"youbot", youbot_actions}, {"human", human_actions}}},
          {"actions_done", actions_done},
          {"actions_failed", actions_failed},
          {"objects", objects},
          {"faults", faults},
          {"events", events_file},
          {"model_hash", model_hash}};
}

RunRecord RunRecord::FromJson(const json& value, const std::string& context) {
  if (!value.is_object()) throw ReportFileError(context + ": a run record must be an object");
  RunRecord run;
  run.seed = Get<std::uint64_t>(value, "seed", context);
  const std::string where = context + " (run seed " + std::to_string(run.seed) + ")";
  const std::string mode = Get<std::string>(value, "mode", where);
  const std::optional<PlanningMode> parsed = ParsePlanningMode(mode);
  if (!parsed) {
    throw ReportFileError(where + ": mode: expected concurrent or sequential, got '" + mode + "'");
  }
  run.mode = *parsed;
  run.status = Get<std::string>(value, "status", where);
  run.reason = Get<std::string>(value, "reason", where);
  run.makespan = Get<double>(value, "makespan", where);
  const json modules = Get<json>(value, "modules", where);
  for (Side side : {Side::kBaxter, Side::kYoubot}) {
    const json entry = Get<json>(modules, SideKey(side).c_str(), where + " modules");
    for (int m = 0; m < 3; ++m) {
      run.module_seconds[static_cast<int>(side)][m] =
          Get<double>(entry, kModuleKeys[m], where + " modules." + SideKey(side));
    }
  }
  const json actions = Get<json>(value, "actions", where);
  run.baxter_actions = Get<double>(actions, "baxter", where + " actions");
  run.youbot_actions = Get<double>(actions, "youbot", where + " actions");
  run.human_actions = Get<double>(actions, "human", where + " actions");
  run.actions_done = Get<int>(value, "actions_done", where);
  run.actions_failed = Get<int>(value, "actions_failed", where);
  run.objects = Get<std::map<std::string, int>>(value, "objects", where);
  run.faults = Get<std::map<std::string, int>>(value, "faults", where);
  run.events_file = Get<std::string>(value, "events", where);
  run.model_hash = Get<std::string>(value, "model_hash", where);
  return run;
}

RunRecord MakeRunRecord(std::uint64_t seed, PlanningMode mode, const std::vector<json>& events,
                        const std::array<std::array<double, 3>, 2>& module_seconds) {
  RunRecord run;
  run.seed = seed;
  run.mode = mode;
  run.status = "unfinished";
  run.makespan = RunEndTime(events);
  run.module_seconds = module_seconds;
  for (const json& event : events) {
    const std::string type = event.at("type").get<std::string>();
    if (type == "run_finished") {
      run.makespan = event.at("total").get<double>();
      run.status = event.at("status").get<std::string>();
      run.reason = event.at("reason").is_string() ? event.at("reason").get<std::string>() : "";
    } else if (type == "object_final") {
      const json& where = event.at("where");
      ++run.objects[where.is_string() ? where.get<std::string>() : where.dump()];
    } else if (type == "fault") {
      const json& kind = event.at("kind");
      ++run.faults[kind.is_string() ? kind.get<std::string>() : kind.dump()];
    }
  }
  const std::vector<ActionBar> bars = ExtractActionBars(events);
  for (const ActionBar& bar : bars) {
    if (bar.result == "done") ++run.actions_done;
    if (bar.result == "failed") ++run.actions_failed;
  }
  run.baxter_actions = BusyTime(bars, IsBaxter);
  run.youbot_actions = BusyTime(bars, IsYoubot);
  run.human_actions = BusyTime(bars, IsOperator);
  return run;
}

RowStats MeanAndSd(const std::vector<double>& values) {
  RowStats stats;
  if (values.empty()) return stats;
  double sum = 0.0;
  for (double v : values) sum += v;
  stats.mean = sum / static_cast<double>(values.size());
  if (values.size() > 1) {
    double squares = 0.0;
    for (double v : values) squares += (v - stats.mean) * (v - stats.mean);
    stats.sd = std::sqrt(squares / static_cast<double>(values.size() - 1));
  }
  return stats;
}

const ModeStats* Summary::Find(PlanningMode mode) const {
  for (const ModeStats& stats : modes) {
    if (stats.mode == mode) return &stats;
  }
  return nullptr;
}

Summary ComputeSummary(std::vector<RunRecord> records) {
  Summary summary;
  // Through the JSON text first: statistics computed here and after a merge (which reads the
  // text back) then see exactly the same numbers.
  for (RunRecord& record : records) {
    const json text = json::parse(FormatJson(record.ToJson(), -1, kSummaryDecimals));
    summary.runs.push_back(RunRecord::FromJson(text, "run record"));
  }
  std::sort(summary.runs.begin(), summary.runs.end(), [](const RunRecord& a, const RunRecord& b) {
    return std::tie(a.mode, a.seed) < std::tie(b.mode, b.seed);
  });
  for (std::size_t i = 1; i < summary.runs.size(); ++i) {
    const RunRecord& a = summary.runs[i - 1];
    const RunRecord& b = summary.runs[i];
    if (a.mode == b.mode && a.seed == b.seed) {
      throw ReportFileError("two runs with mode " + ToString(a.mode) + " and seed " +
                            std::to_string(a.seed) + " (" + a.events_file + ", " + b.events_file +
                            "): a seed may appear in one folder only");
    }
  }
  std::map<PlanningMode, std::vector<RunRecord>> by_mode;
  for (const RunRecord& run : summary.runs) by_mode[run.mode].push_back(run);
  for (const auto& [mode, runs] : by_mode) {
    ModeStats stats;
    stats.mode = mode;
    std::vector<double> makespans;
    for (const RunRecord& run : runs) {
      stats.seeds.push_back(run.seed);
      if (run.status == "completed") ++stats.completed;
      makespans.push_back(run.makespan);
    }
    stats.makespan = MeanAndSd(makespans);
    stats.baxter = MakeSideTable(runs, Side::kBaxter);
    stats.youbot = MakeSideTable(runs, Side::kYoubot);
    summary.modes.push_back(std::move(stats));
  }
  return summary;
}

json SummaryToJson(const Summary& summary) {
  json runs = json::array();
  for (const RunRecord& run : summary.runs) runs.push_back(run.ToJson());
  json statistics = json::object();
  for (const ModeStats& stats : summary.modes) {
    statistics[ToString(stats.mode)] = {
        {"runs", stats.seeds.size()},
        {"seeds", stats.seeds},
        {"completed", stats.completed},
        {"makespan", {{"mean", stats.makespan.mean}, {"sd", stats.makespan.sd}}},
        {"baxter", SideJson(Side::kBaxter, stats.baxter)},
        {"youbot", SideJson(Side::kYoubot, stats.youbot)}};
  }
  json result = {{"format", "conchrc-summary/1"}, {"runs", runs}, {"statistics", statistics}};
  const ModeStats* concurrent = summary.Find(PlanningMode::kConcurrent);
  const ModeStats* sequential = summary.Find(PlanningMode::kSequential);
  if (concurrent != nullptr && sequential != nullptr && concurrent->makespan.mean > 0.0) {
    result["comparison"] = {{"concurrent_makespan", concurrent->makespan.mean},
                            {"sequential_makespan", sequential->makespan.mean},
                            {"ratio", sequential->makespan.mean / concurrent->makespan.mean}};
  }
  return result;
}

std::string SummaryText(const Summary& summary) {
  return FormatJson(SummaryToJson(summary), 2, kSummaryDecimals) + "\n";
}

std::vector<RunRecord> ReadSummaryRecords(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ReportFileError("cannot read " + path.string());
  json value;
  try {
    value = json::parse(in);
  } catch (const json::exception& error) {
    // parse_error, and out_of_range for a number beyond a double (1e400; found by fuzz/merge)
    throw ReportFileError(path.string() + ": not JSON: " + error.what());
  }
  if (!value.is_object() || !value.contains("format") || value["format"] != "conchrc-summary/1") {
    throw ReportFileError(path.string() + ": expected \"format\": \"conchrc-summary/1\"");
  }
  if (!value.contains("runs") || !value["runs"].is_array()) {
    throw ReportFileError(path.string() + ": expected an array `runs`");
  }
  std::vector<RunRecord> records;
  std::size_t index = 0;
  for (const json& run : value["runs"]) {
    records.push_back(
        RunRecord::FromJson(run, path.string() + ": runs[" + std::to_string(index++) + "]"));
  }
  return records;
}

}  // namespace conchrc::report
