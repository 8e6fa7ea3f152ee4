#include "app/calibrate_report.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Format(const char* format, double a) {
  char text[64];
  std::snprintf(text, sizeof text, format, a);
  return text;
}

std::string Relative(const std::string& path, const fs::path& folder) {
  if (path.empty()) return path;
  const fs::path absolute = fs::absolute(path).lexically_normal();
  const fs::path relative = absolute.lexically_relative(fs::absolute(folder).lexically_normal());
  return relative.empty() ? absolute.string() : relative.string();
}

void AppendYaml(const json& value, int indent, std::string* out) {
  for (const auto& [key, child] : value.items()) {
    out->append(static_cast<std::size_t>(indent), ' ');
    out->append(key);
    out->push_back(':');
    if (child.is_object()) {
      out->push_back('\n');
      AppendYaml(child, indent + 2, out);
    } else {
      // JSON scalars are YAML scalars (a double-quoted string, a number)
      out->push_back(' ');
      out->append(child.dump());
      out->push_back('\n');
    }
  }
}

std::string ParameterName(int i) { return std::string(Spec(i).key); }

}  // namespace

// The scenario's field of each parameter, in the fit's order.
constexpr double ScenarioConfig::*kFields[kCalibrationParameters] = {
    &ScenarioConfig::baxter_speed,         &ScenarioConfig::youbot_speed,
    &ScenarioConfig::operator_pace,        &ScenarioConfig::view_settle,
    &ScenarioConfig::youbot_gripper_dwell, &ScenarioConfig::base_settle};

ScenarioConfig WithParameters(ScenarioConfig config, const ParameterVector& parameters) {
  for (int i = 0; i < kCalibrationParameters; ++i) config.*kFields[i] = parameters[i];
  return config;
}

ParameterVector ParametersOf(const ScenarioConfig& config) {
  ParameterVector parameters{};
  for (int i = 0; i < kCalibrationParameters; ++i) parameters[i] = config.*kFields[i];
  return parameters;
}

std::string ScenarioYaml(const ScenarioConfig& config, const fs::path& file,
                         const std::vector<std::string>& header) {
  json value = ToJson(config);
  value.erase("source");
  const fs::path folder = fs::absolute(file).parent_path();
  for (const char* key : {"cell", "graph", "sequential_graph", "har_models"}) {
    value[key] = Relative(value[key].get<std::string>(), folder);
  }
  std::string out;
  for (const std::string& line : header) {
    out.append(line.empty() ? "#" : "# ");
    out.append(line);
    out.push_back('\n');
  }
  out.push_back('\n');
  AppendYaml(value, 0, &out);
  return out;
}

std::string CalibrationReport(const CalibrationTarget& target, const FitResult& fit,
                              const std::string& command) {
  const Evaluation& best = fit.evaluations.at(fit.best);
  std::ostringstream out;
  out << "# Calibration\n\n";
  out << "Command: `" << command << "`\n\n";
  out << "Target: " << target.source;
  if (!target.description.empty()) out << " (" << target.description << ")";
  if (target.runs > 0) out << ", " << target.runs << " run(s)";
  out << ".\n\nBest of " << fit.evaluations.size() << " evaluation(s): number " << fit.best + 1
      << ", loss " << Format("%.4f", best.loss) << " over " << best.runs << " run(s) ("
      << best.completed << " completed)" << (fit.converged ? "; converged" : "") << ".";
  const std::array<bool, kTargetRows> counted = LossRows(fit.options.fitted);
  std::string rows;
  for (TargetRow row : kAllTargetRows) {
    if (!counted[static_cast<int>(row)] || !target.row(row)) continue;
    rows += (rows.empty() ? "" : ", ") + std::string(TargetRowKey(row));
  }
  out << " The loss counts the rows a fitted parameter moves: " << rows << ".\n";
  out << "\n## Parameters\n\n| parameter | bounds | start | fitted |\n|---|---|---|---|\n";
  for (int i = 0; i < kCalibrationParameters; ++i) {
    const ParameterSpec& spec = Spec(i);
    const bool has_row = target.row(spec.row).has_value();
    out << "| " << spec.key << " | " << Format("%.3g", fit.options.low[i]) << " .. "
        << Format("%.3g", fit.options.high[i]) << " | "
        << Format("%.3f", fit.evaluations.front().parameters[i]) << " | "
        << Format("%.3f", best.parameters[i])
        << (!fit.options.fitted[i] ? " (not fitted: held at its start)"
            : has_row              ? ""
                      : " (not fitted: no target row " + std::string(TargetRowKey(spec.row)) + ")")
        << " |\n";
  }
  out << "\n## Rows (seconds)\n\n"
         "| row | target mean | target sd | tolerance | twin mean | twin sd | twin - target | "
         "within |\n|---|---|---|---|---|---|---|---|\n";
  for (TargetRow row : kAllTargetRows) {
    const std::optional<RowTarget>& wanted = target.row(row);
    const int r = static_cast<int>(row);
    out << "| " << TargetRowLabel(row) << " | ";
    if (wanted) {
      const double difference = best.mean[r] - wanted->mean;
      out << Format("%.2f", wanted->mean) << " | " << Format("%.2f", wanted->sd) << " | "
          << Format("%.2f", wanted->Tolerance()) << " | " << Format("%.2f", best.mean[r]) << " | "
          << Format("%.2f", best.sd[r]) << " | " << Format("%+.2f", difference) << " | "
          << (std::abs(difference) <= wanted->Tolerance() ? "yes" : "no") << " |\n";
    } else {
      out << "- | - | - | " << Format("%.2f", best.mean[r]) << " | " << Format("%.2f", best.sd[r])
          << " | - | - |\n";
    }
  }
  out << "\nThe twin's collaboration is its youBot actions plus human actions (the youBot "
         "sub-table's Total without the measured module rows, see app/calibrate_target.h).\n";
  out << "\n## Evaluations\n\n| # | ";
  for (int i = 0; i < kCalibrationParameters; ++i) out << ParameterName(i) << " | ";
  for (TargetRow row : kAllTargetRows) out << TargetRowKey(row) << " | ";
  out << "completed | loss |\n|---|";
  for (int i = 0; i < kCalibrationParameters + kTargetRows + 2; ++i) out << "---|";
  out << "\n";
  for (std::size_t k = 0; k < fit.evaluations.size(); ++k) {
    const Evaluation& e = fit.evaluations[k];
    out << "| " << k + 1 << " | ";
    for (double p : e.parameters) out << Format("%.3f", p) << " | ";
    for (double m : e.mean) out << Format("%.2f", m) << " | ";
    out << e.completed << "/" << e.runs << " | " << Format("%.4f", e.loss) << " |\n";
  }
  return out.str();
}

json CalibrationJson(const CalibrationTarget& target, const FitResult& fit,
                     const std::string& command) {
  json rows = json::object();
  for (TargetRow row : kAllTargetRows) {
    if (const auto& wanted = target.row(row)) {
      rows[std::string(TargetRowKey(row))] = {
          {"mean", wanted->mean}, {"sd", wanted->sd}, {"tolerance", wanted->Tolerance()}};
    }
  }
  json parameters = json::array();
  for (int i = 0; i < kCalibrationParameters; ++i) {
    const ParameterSpec& spec = Spec(i);
    parameters.push_back({{"key", spec.key},
                          {"low", fit.options.low[i]},
                          {"high", fit.options.high[i]},
                          {"row", TargetRowKey(spec.row)},
                          {"fitted", fit.options.fitted[i] && target.row(spec.row).has_value()}});
  }
  json evaluations = json::array();
  for (const Evaluation& e : fit.evaluations) {
    json mean = json::object();
    json sd = json::object();
    for (TargetRow row : kAllTargetRows) {
      mean[std::string(TargetRowKey(row))] = e.mean[static_cast<int>(row)];
      sd[std::string(TargetRowKey(row))] = e.sd[static_cast<int>(row)];
    }
    json values = json::object();
    for (int i = 0; i < kCalibrationParameters; ++i) values[ParameterName(i)] = e.parameters[i];
    evaluations.push_back({{"parameters", values},
                           {"mean", mean},
                           {"sd", sd},
                           {"runs", e.runs},
                           {"completed", e.completed},
                           {"loss", std::isfinite(e.loss) ? json(e.loss) : json(nullptr)}});
  }
  json best = json::object();
  for (int i = 0; i < kCalibrationParameters; ++i) {
    best[ParameterName(i)] = fit.evaluations.at(fit.best).parameters[i];
  }
  return {{"format", "conchrc-calibration/1"},
          {"command", command},
          {"target", {{"source", target.source}, {"runs", target.runs}, {"rows", rows}}},
          {"parameters", parameters},
          {"evaluations", evaluations},
          {"best", {{"index", fit.best}, {"parameters", best}}},
          {"converged", fit.converged}};
}

}  // namespace conchrc::app
