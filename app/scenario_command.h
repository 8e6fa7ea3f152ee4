// What the scenario commands (`run`, `view`, `bridge`) share: their options (the cell, the
// scenario file, the planning mode, the batch flags), loading the scenario and the cell its
// overrides describe, and the batch setup whose manifest says what ran.
#ifndef CONCHRC_APP_SCENARIO_COMMAND_H_
#define CONCHRC_APP_SCENARIO_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/batch.h"
#include "app/cell_options.h"
#include "app/scenario/scenario_config.h"
#include "twin/cell_config.h"

namespace conchrc::app {

struct ScenarioCommandOptions {
  CellOptions cell;
  std::string scenario_file;  // empty: the shipped models/scenario/inspection.yaml
  std::string mode;           // empty: the scenario file's
  BatchOptions batch;
  std::vector<std::string> arguments;  // argv[1...], for a batch's child processes
};

// Adds --cell, --set, --scenario, --mode (concurrent or sequential, and "both" if `allow_both`)
// and the batch flags (--seed, --runs, --jobs, --shard, --out, --force) to `command`.
void AddScenarioCommandOptions(CLI::App* command, ScenarioCommandOptions* options, bool allow_both);

// A scenario command's inputs, loaded: the scenario with its `--set` keys applied, the cell
// keys of `--set` kept apart (every run's cell applies them again with its seed: CellForSeed),
// and the cell they describe.
struct LoadedScenario {
  ScenarioConfig scenario;
  CellOptions cell_options;
  twin::CellConfig base_cell;
};

// Throws std::invalid_argument (twin::ConfigError) naming the file or key on bad input.
LoadedScenario LoadScenario(const ScenarioCommandOptions& options);

// The batch every scenario command runs: the modes of --mode (app::ModesFor), the command line,
// and the manifest's `scenario`, `cell`, `cell_overrides` and `mode` (--mode as given, else the
// scenario file's). Each command adds its own manifest keys to `config`.
BatchSetup ScenarioBatchSetup(const ScenarioCommandOptions& options, const LoadedScenario& loaded);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_COMMAND_H_
