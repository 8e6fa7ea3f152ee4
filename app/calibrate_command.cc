#include "app/calibrate_command.h"

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/bench/process.h"
#include "app/calibrate_fit.h"
#include "app/calibrate_report.h"
#include "app/calibrate_target.h"
#include "app/cell_options.h"
#include "app/report/event_log.h"
#include "app/report/run_summary.h"
#include "perception/output_file.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;

struct CalibrateOptions {
  std::string target;
  CellOptions cell;
  std::string scenario_file;
  std::uint64_t seed = 1;
  int seeds = 3;
  int jobs = 2;
  int evaluations = 8;
  std::string out;
  std::string write_scenario;
  bool force = false;
  std::vector<std::string> fit;     // keys the fit moves (empty: every parameter)
  std::vector<std::string> bounds;  // KEY=LOW:HIGH, narrower bounds of the fit
};

std::string Number(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3f", value);
  return text;
}

// --fit and --bound into the fit's options (bounds first, so the start is checked against
// them). Throws std::invalid_argument naming the option and the key.
void ApplyParameterOptions(const CalibrateOptions& options, FitOptions* fit) {
  if (!options.fit.empty()) fit->fitted.fill(false);
  for (const std::string& key : options.fit) {
    const int i = ParameterIndex(key);
    if (i < 0) {
      std::string known;
      for (int j = 0; j < kCalibrationParameters; ++j) {
        known += ' ';
        known += Spec(j).key;
      }
      throw std::invalid_argument("--fit " + key + ": not a parameter of the fit (one of" + known +
                                  ")");
    }
    fit->fitted[i] = true;
  }
  for (const std::string& bound : options.bounds) {
    const std::size_t equals = bound.find('=');
    const std::size_t colon = bound.find(':', equals == std::string::npos ? 0 : equals);
    const std::string key = bound.substr(0, equals);
    const int i = ParameterIndex(key);
    if (i < 0) {
      throw std::invalid_argument("--bound " + bound + ": " + key +
                                  " is not a parameter of the fit");
    }
    double low = 0.0, high = 0.0;
    bool parsed = equals != std::string::npos && colon != std::string::npos;
    if (parsed) {
      try {
        std::size_t used_low = 0, used_high = 0;
        const std::string low_text = bound.substr(equals + 1, colon - equals - 1);
        const std::string high_text = bound.substr(colon + 1);
        low = std::stod(low_text, &used_low);
        high = std::stod(high_text, &used_high);
        parsed = used_low == low_text.size() && used_high == high_text.size();
      } catch (const std::exception&) {
        parsed = false;
      }
    }
    if (!parsed) {
      throw std::invalid_argument("--bound " + bound + ": expected " + key + "=LOW:HIGH");
    }
    const ParameterSpec& spec = Spec(i);
    if (!(low >= spec.low && high <= spec.high && low <= high)) {
      throw std::invalid_argument("--bound " + bound + ": the bounds of " + key +
                                  " must lie within " + Number(spec.low) + " .. " +
                                  Number(spec.high) + " with LOW <= HIGH (docs/calibration.md)");
    }
    fit->low[i] = low;
    fit->high[i] = high;
  }
}

// The last lines of a child's log, for an error message.
std::string Tail(const fs::path& log, std::size_t lines) {
  std::ifstream in(log);
  std::vector<std::string> all;
  for (std::string line; std::getline(in, line);) all.push_back(line);
  std::string out;
  for (std::size_t i = all.size() > lines ? all.size() - lines : 0; i < all.size(); ++i) {
    out += "\n  " + all[i];
  }
  return out;
}

// A run-folder target must come from the cell calibrated: the model of its first run's seed,
// built here with the same cell file and overrides, must hash the same.
void CheckSameCell(const CalibrationTarget& target, const CellOptions& cell_options) {
  if (target.model_hashes.empty()) return;
  const auto& [seed, hash] = target.model_hashes.front();
  const twin::CellConfig config = CellForSeed(ResolveCellConfig(cell_options), cell_options, seed);
  const std::string ours = twin::Cell::Build(config).ModelHash();
  if (ours != hash) {
    throw CalibrationTargetError(
        target.source + "/summary.json: run seed " + std::to_string(seed) +
        " is of another cell (model hash " + hash + "; the cell calibrated, " + config.source +
        " with " + std::to_string(cell_options.overrides.size()) + " override(s), gives " + ours +
        "): give the same --cell and --set objects.* as the target's run");
  }
}

void RunCalibrate(const CalibrateOptions& options, const std::string& command) {
  // everything checked before the first run: the target, the scenario and its overrides, the
  // cell of a run-folder target, the output folder
  const CalibrationTarget target = LoadCalibrationTarget(options.target);
  ScenarioConfig scenario = LoadScenarioConfig(options.scenario_file);
  const CellOptions cell_options = SplitScenarioOverrides(options.cell, &scenario);
  CheckSameCell(target, cell_options);
  if (options.seeds < 1 || options.seeds > 1000) {
    throw std::invalid_argument("--seeds " + std::to_string(options.seeds) +
                                ": expected 1 .. 1000 runs per candidate");
  }
  if (options.jobs < 1 || options.jobs > 256) {
    throw std::invalid_argument("--jobs " + std::to_string(options.jobs) + ": expected 1 .. 256");
  }
  if (options.evaluations < 1 || options.evaluations > 100) {
    throw std::invalid_argument("--evaluations " + std::to_string(options.evaluations) +
                                ": expected 1 .. 100");
  }
  FitOptions fit_options;
  fit_options.max_evaluations = options.evaluations;
  ApplyParameterOptions(options, &fit_options);
  bool fits_something = false;
  for (int i = 0; i < kCalibrationParameters; ++i) {
    fits_something =
        fits_something || (fit_options.fitted[i] && target.row(Spec(i).row).has_value());
  }
  if (!fits_something) {
    throw CalibrationTargetError(target.source +
                                 ": no row that a fitted parameter drives (baxter_actions, "
                                 "youbot_actions, human_actions)");
  }
  // the start: the scenario's values, into the fit's bounds; a parameter held out of the fit
  // must lie within them as it is
  ParameterVector start = ParametersOf(scenario);
  for (int i = 0; i < kCalibrationParameters; ++i) {
    if (fit_options.fitted[i]) {
      start[i] = std::clamp(start[i], fit_options.low[i], fit_options.high[i]);
    } else {
      // not moved: only the physical bounds apply (the scenario's key ranges may be wider)
      fit_options.low[i] = std::min(fit_options.low[i], start[i]);
      fit_options.high[i] = std::max(fit_options.high[i], start[i]);
    }
  }
  fit_options.start = start;
  CheckFitOptions(fit_options);
  const fs::path out = options.out.empty() ? fs::path("calibration") : fs::path(options.out);
  std::error_code error;
  if (fs::exists(out, error) && !fs::is_directory(out, error)) {
    throw std::invalid_argument("--out " + out.string() + ": not a folder");
  }
  if (fs::is_directory(out, error) && !fs::is_empty(out, error) && !options.force) {
    throw std::invalid_argument("--out " + out.string() +
                                ": the folder is not empty (--force replaces its outputs)");
  }
  fs::create_directories(out, error);
  if (error) throw std::invalid_argument("--out " + out.string() + ": " + error.message());
  const fs::path scenario_file =
      options.write_scenario.empty() ? out / "scenario.yaml" : fs::path(options.write_scenario);
  // the output file's folder must exist (nothing is written before the fit ends)
  perception::ResolveOutputPath(scenario_file);

  const std::string self = bench::SelfExecutable();
  int index = 0;
  const Evaluator evaluate = [&](const ParameterVector& parameters) {
    ++index;
    const fs::path folder = out / ("eval-" + std::to_string(index));
    const fs::path log = out / ("eval-" + std::to_string(index) + ".log");
    std::vector<std::string> argv = {self, "run"};
    if (!options.scenario_file.empty())
      argv.insert(argv.end(), {"--scenario", options.scenario_file});
    if (!options.cell.cell_file.empty())
      argv.insert(argv.end(), {"--cell", options.cell.cell_file});
    for (const std::string& assignment : options.cell.overrides) {
      argv.insert(argv.end(), {"--set", assignment});
    }
    for (int i = 0; i < kCalibrationParameters; ++i) {
      argv.insert(argv.end(), {"--set", std::string(Spec(i).key) + "=" + Number(parameters[i])});
    }
    argv.insert(argv.end(),
                {"--runs", std::to_string(options.seeds), "--seed", std::to_string(options.seed),
                 "--jobs", std::to_string(options.jobs), "--out", folder.string(), "--force"});
    bench::ProcessOptions process;
    process.stderr_file = log.string() + ".stderr";
    process.capture_output = true;
    const bench::ProcessResult result = bench::RunProcess(argv, process);
    {
      std::ofstream text(log, std::ios::binary);
      text << result.output;
      std::ifstream err(process.stderr_file, std::ios::binary);
      text << err.rdbuf();
    }
    fs::remove(process.stderr_file, error);
    // 0: every run completed; 3: one stalled (its summary is written: a loss of +infinity)
    if (result.exit_code == 2) {
      throw std::invalid_argument("calibrate: `conchrc run` refused its input (" + log.string() +
                                  "):" + Tail(log, 3));
    }
    if (result.exit_code != 0 && result.exit_code != 3) {
      throw std::runtime_error("calibrate: evaluation " + std::to_string(index) + " failed (exit " +
                               std::to_string(result.exit_code) + ", signal " +
                               std::to_string(result.signal) + ", " + log.string() +
                               "):" + Tail(log, 5));
    }
    Evaluation evaluation;
    std::array<std::vector<double>, kTargetRows> values;
    for (const report::RunRecord& run : report::ReadSummaryRecords(folder / "summary.json")) {
      ++evaluation.runs;
      if (run.status == "completed") ++evaluation.completed;
      const auto rows = TwinRows(run);
      for (int r = 0; r < kTargetRows; ++r) values[r].push_back(rows[r]);
    }
    for (int r = 0; r < kTargetRows; ++r) {
      const report::RowStats stats = report::MeanAndSd(values[r]);
      evaluation.mean[r] = stats.mean;
      evaluation.sd[r] = stats.sd;
    }
    std::fprintf(stderr, "calibrate: evaluation %d: %.1f s wall\n", index, result.wall_seconds);
    return evaluation;
  };
  const auto progress = [&](const Evaluation& e, int k) {
    std::ostringstream line;
    line << "calibrate: evaluation " << k + 1 << "/" << options.evaluations << ":";
    for (int i = 0; i < kCalibrationParameters; ++i) {
      line << (i ? "," : "") << " " << Spec(i).key << " " << Number(e.parameters[i]);
    }
    line << " ->";
    for (TargetRow row : kAllTargetRows) {
      line << " " << TargetRowKey(row) << " " << Number(e.mean[static_cast<int>(row)]);
      if (const auto& wanted = target.row(row)) line << " (target " << Number(wanted->mean) << ")";
    }
    line << "; " << e.completed << "/" << e.runs << " completed; loss " << e.loss << "\n";
    std::cerr << line.str() << std::flush;
  };
  std::cerr << "calibrate: target " << target.source << "; " << options.seeds
            << " seed(s) per candidate from " << options.seed << ", " << options.jobs
            << " job(s), at most " << options.evaluations << " evaluations\n";
  const FitResult fit = Fit(target, evaluate, fit_options, progress);
  const Evaluation& best = fit.evaluations[fit.best];

  const ScenarioConfig calibrated = WithParameters(scenario, best.parameters);
  std::string fitted;
  for (int i = 0; i < kCalibrationParameters; ++i) {
    if (!fit_options.fitted[i]) continue;
    fitted +=
        (fitted.empty() ? "" : ", ") + std::string(Spec(i).key) + " " + Number(best.parameters[i]);
  }
  std::vector<std::string> header = {
      "The inspection scenario calibrated by `conchrc calibrate` against " + target.source +
          (target.description.empty() ? "" : " (" + target.description + ")") + ".",
      "Command: " + command,
      "Fitted (docs/calibration.md): " + fitted + "; loss " + Number(best.loss) + " over " +
          std::to_string(best.runs) + " run(s); report: report.md of the calibration folder.",
      "Every other key is the calibrated scenario's as it was."};
  if (!cell_options.overrides.empty()) {
    std::string overrides;
    for (const std::string& o : cell_options.overrides) overrides += " --set " + o;
    header.push_back("The cell was run with" + overrides + " (not part of this file).");
  }
  perception::WriteFileAtomically(scenario_file, ScenarioYaml(calibrated, scenario_file, header));
  perception::WriteFileAtomically(out / "report.md", CalibrationReport(target, fit, command));
  perception::WriteFileAtomically(
      out / "calibration.json",
      report::FormatJson(CalibrationJson(target, fit, command), 2, 6) + "\n");
  std::cout << CalibrationReport(target, fit, command);
  std::cout << "calibrated scenario: " << scenario_file.string() << "\n";
}

}  // namespace

void RegisterCalibrateCommand(CLI::App& app) {
  auto options = std::make_shared<CalibrateOptions>();
  CLI::App* command =
      app.add_subcommand("calibrate", "fit the twin's timing parameters to measured Table I rows");
  command
      ->add_option("target", options->target,
                   "a YAML file of Table I rows (models/calibration/paper_table1.yaml) or a run "
                   "folder as `conchrc run --out` writes")
      ->required();
  AddCellOptions(command, &options->cell);
  command->add_option("--scenario", options->scenario_file,
                      "the scenario to calibrate (default: the shipped inspection scenario)");
  command->add_option("--seed", options->seed, "first seed of every candidate's runs");
  command->add_option("--seeds", options->seeds, "runs (seeds) per candidate, 1 .. 1000");
  command->add_option("--jobs", options->jobs, "parallel child processes per candidate");
  command->add_option("--evaluations", options->evaluations, "candidates at most, 1 .. 100");
  command->add_option("--out", options->out,
                      "calibration folder (default: calibration); must be empty unless --force");
  command->add_option("--write-scenario", options->write_scenario,
                      "where the calibrated scenario goes (default: <out>/scenario.yaml); its "
                      "paths are written relative to its folder");
  command->add_flag("--force", options->force, "replace the outputs of a non-empty --out");
  command
      ->add_option("--fit", options->fit,
                   "the parameters the fit moves, comma-separated keys (default: all; the "
                   "others stay at the scenario's values): timing.baxter_speed, "
                   "timing.youbot_speed, operator.pace, timing.view_settle, "
                   "timing.youbot_gripper_dwell, timing.base_settle")
      ->delimiter(',');
  command->add_option("--bound", options->bounds,
                      "KEY=LOW:HIGH: the fit keeps KEY within LOW .. HIGH, inside its physical "
                      "bounds (docs/calibration.md); repeatable");
  command->footer(
      "Exit codes: 0 calibrated (the report says which rows are within their tolerance); 2 bad "
      "input (the target: unknown row, negative time, a run folder of another cell; the "
      "scenario, a flag); 1 internal error.");
  command->callback([options] {
    std::string text = "conchrc calibrate " + options->target;
    if (!options->scenario_file.empty()) text += " --scenario " + options->scenario_file;
    for (const std::string& o : options->cell.overrides) text += " --set " + o;
    if (!options->fit.empty()) {
      text += " --fit ";
      for (std::size_t i = 0; i < options->fit.size(); ++i) {
        text += (i ? "," : "") + options->fit[i];
      }
    }
    for (const std::string& b : options->bounds) text += " --bound " + b;
    text += " --seed " + std::to_string(options->seed) + " --seeds " +
            std::to_string(options->seeds) + " --evaluations " +
            std::to_string(options->evaluations);
    RunCalibrate(*options, text);
  });
}

}  // namespace conchrc::app
