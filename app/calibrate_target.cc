#include "app/calibrate_target.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "app/report/event_log.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;

constexpr std::array<std::string_view, kTargetRows> kKeys = {"baxter_actions", "youbot_actions",
                                                             "human_actions", "collaboration"};
constexpr std::array<std::string_view, kTargetRows> kLabels = {
    "Baxter actions", "youBot actions", "Human actions", "Collaboration (youBot Total)"};

std::string KnownRows() {
  std::string out;
  for (std::string_view key : kKeys) out += (out.empty() ? "" : ", ") + std::string(key);
  return out;
}

// A row's {mean, sd}: numbers, finite, mean > 0, sd >= 0.
RowTarget ReadRow(const YAML::Node& node, const std::string& source, const std::string& key) {
  twin::YamlReader reader(node, source, "rows." + key);
  if (!node.IsMap()) reader.Fail(node, "rows." + key, "expected a mapping {mean: s, sd: s}");
  RowTarget row;
  row.mean = std::nan("");
  reader.Read("mean", &row.mean);
  reader.Read("sd", &row.sd);
  reader.Finish();
  if (!node["mean"]) reader.Fail(node, "rows." + key + ".mean", "missing (seconds, > 0)");
  if (!std::isfinite(row.mean) || row.mean <= 0.0) {
    reader.Fail(node["mean"], "rows." + key + ".mean",
                "expected a time in seconds above 0, got " + twin::YamlReader::Number(row.mean));
  }
  if (!std::isfinite(row.sd) || row.sd < 0.0) {
    reader.Fail(node["sd"], "rows." + key + ".sd",
                "expected a standard deviation in seconds, at least 0, got " +
                    twin::YamlReader::Number(row.sd));
  }
  return row;
}

}  // namespace

std::string_view TargetRowKey(TargetRow row) { return kKeys[static_cast<int>(row)]; }
std::string_view TargetRowLabel(TargetRow row) { return kLabels[static_cast<int>(row)]; }

std::optional<TargetRow> TargetRowFromKey(std::string_view key) {
  for (TargetRow row : kAllTargetRows) {
    if (TargetRowKey(row) == key) return row;
  }
  return std::nullopt;
}

double RowTarget::Tolerance() const { return std::max(sd, 0.1 * mean); }

std::array<double, kTargetRows> TwinRows(const report::RunRecord& run) {
  return {run.baxter_actions, run.youbot_actions, run.human_actions,
          run.youbot_actions + run.human_actions};
}

CalibrationTarget ParseTargetYaml(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(twin::NormalizeLineEnds(text));
  } catch (const YAML::Exception& error) {
    throw CalibrationTargetError(source + ":" + std::to_string(error.mark.line + 1) +
                                 ": not valid YAML: " + error.msg);
  }
  if (!root.IsMap()) {
    throw CalibrationTargetError(source +
                                 ": expected a mapping with `rows` (a Table I target) or a run "
                                 "folder");
  }
  CalibrationTarget target;
  target.source = source;
  try {
    twin::YamlReader reader(root, source, "");
    reader.Read("source", &target.description);
    reader.ReadInt("runs", &target.runs, 0, 1000000);
    const YAML::Node rows = reader.Get("rows");
    if (!rows || !rows.IsMap() || rows.size() == 0) {
      reader.Fail(rows ? rows : root, "rows",
                  "expected a mapping of one or more of " + KnownRows());
    }
    twin::YamlReader::RejectDuplicateKeys(rows, source, "rows");
    for (const auto& entry : rows) {
      const std::string key = entry.first.as<std::string>();
      const std::optional<TargetRow> row = TargetRowFromKey(key);
      if (!row)
        reader.Fail(entry.first, "rows." + key, "unknown row; expected one of " + KnownRows());
      target.rows[static_cast<int>(*row)] = ReadRow(entry.second, source, key);
    }
    reader.Finish();
  } catch (const twin::ConfigError& error) {
    throw CalibrationTargetError(error.what());
  }
  return target;
}

CalibrationTarget TargetFromRecords(const std::vector<report::RunRecord>& records,
                                    const std::string& source) {
  CalibrationTarget target;
  target.source = source;
  target.description = "run folder " + source;
  std::array<std::vector<double>, kTargetRows> values;
  for (const report::RunRecord& run : records) {
    if (run.mode != report::PlanningMode::kConcurrent) continue;
    if (run.status != "completed") {
      throw CalibrationTargetError(source + ": run seed " + std::to_string(run.seed) + " is " +
                                   run.status +
                                   ", not completed: a target's runs must have completed");
    }
    const auto rows = TwinRows(run);
    for (int r = 0; r < kTargetRows; ++r) values[r].push_back(rows[r]);
    target.model_hashes.emplace_back(run.seed, run.model_hash);
  }
  if (values[0].empty()) {
    throw CalibrationTargetError(source + "/summary.json: no completed concurrent-mode run");
  }
  target.runs = static_cast<int>(values[0].size());
  for (int r = 0; r < kTargetRows; ++r) {
    const report::RowStats stats = report::MeanAndSd(values[r]);
    if (!(stats.mean > 0.0)) {
      throw CalibrationTargetError(source + "/summary.json: row " +
                                   std::string(kKeys[static_cast<std::size_t>(r)]) +
                                   ": mean is not above 0 s");
    }
    target.rows[r] = RowTarget{stats.mean, stats.sd};
  }
  return target;
}

CalibrationTarget LoadCalibrationTarget(const fs::path& path) {
  std::error_code error;
  if (fs::is_directory(path, error)) {
    const fs::path summary = path / "summary.json";
    if (!fs::is_regular_file(summary, error)) {
      throw CalibrationTargetError(path.string() +
                                   ": a folder target must be a run folder with summary.json "
                                   "(as `conchrc run --out` writes)");
    }
    try {
      return TargetFromRecords(report::ReadSummaryRecords(summary), path.string());
    } catch (const report::ReportFileError& e) {
      throw CalibrationTargetError(e.what());
    }
  }
  if (!fs::is_regular_file(path, error)) {
    throw CalibrationTargetError(path.string() +
                                 ": no such target (expected a YAML file of Table I rows or a "
                                 "run folder)");
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  if (!in && !in.eof()) throw CalibrationTargetError(path.string() + ": cannot be read");
  return ParseTargetYaml(text.str(), path.string());
}

}  // namespace conchrc::app
