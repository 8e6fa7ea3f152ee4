#include "app/cell_options.h"

#include <algorithm>

#include "twin/cell.h"

namespace conchrc::app {

void AddCellOptions(CLI::App* command, CellOptions* options) {
  command->add_option("--cell", options->cell_file,
                      "cell description (YAML); default: the shipped inspection cell");
  command->add_option("--set", options->overrides,
                      "override a cell key, e.g. --set objects.count=2 --set objects.seed=7 "
                      "--set objects.labels=FAULTY,NA");
}

twin::CellConfig ResolveCellConfig(const CellOptions& options) {
  twin::CellConfig config =
      twin::LoadCellConfig(options.cell_file.empty() ? twin::DefaultCellPath() : options.cell_file);
  for (const std::string& assignment : options.overrides) twin::ApplyOverride(&config, assignment);
  return config;
}

CellOptions SplitScenarioOverrides(const CellOptions& options, ScenarioConfig* scenario) {
  CellOptions cell = options;
  cell.overrides.clear();
  for (const std::string& assignment : options.overrides) {
    const bool cell_key =
        assignment.rfind("objects.", 0) == 0 || assignment.rfind("timestep=", 0) == 0;
    if (cell_key) {
      cell.overrides.push_back(assignment);
    } else {
      ApplyScenarioOverride(scenario, assignment);
    }
  }
  if (cell.cell_file.empty()) cell.cell_file = scenario->cell;
  return cell;
}

twin::CellConfig CellForSeed(const twin::CellConfig& base, const CellOptions& options,
                             std::uint64_t seed) {
  twin::CellConfig config = base;
  const bool explicit_seed =
      std::any_of(options.overrides.begin(), options.overrides.end(),
                  [](const std::string& a) { return a.rfind("objects.seed=", 0) == 0; });
  if (!explicit_seed) config.objects.seed = seed;
  return config;
}

void RequireCamera(const twin::Cell& cell, const std::string& camera, const std::string& key) {
  const std::vector<std::string> cameras = cell.CameraNames();
  if (std::find(cameras.begin(), cameras.end(), camera) == cameras.end()) {
    throw twin::ConfigError(key + ": no camera '" + camera + "' in the cell " +
                            cell.config().source);
  }
}

}  // namespace conchrc::app
