// Options every cell-using subcommand shares: which cell file, and key=value overrides.
#ifndef CONCHRC_APP_CELL_OPTIONS_H_
#define CONCHRC_APP_CELL_OPTIONS_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <string>
#include <vector>

#include "app/scenario/scenario_config.h"
#include "twin/cell.h"
#include "twin/cell_config.h"

namespace conchrc::app {

struct CellOptions {
  std::string cell_file;               // empty: the shipped models/cell/inspection_cell.yaml
  std::vector<std::string> overrides;  // key=value, e.g. objects.count=2
};

// Adds --cell and --set to `command`.
void AddCellOptions(CLI::App* command, CellOptions* options);

// Loads the cell file and applies the overrides (CellConfigError on bad input).
twin::CellConfig ResolveCellConfig(const CellOptions& options);

// For the scenario commands (`run`, `view`): splits `options.overrides` into cell keys
// (objects.*, timestep=), kept in the returned options, and every other key, applied to
// `scenario` (twin::ConfigError naming the key). The cell file defaults to the scenario's.
CellOptions SplitScenarioOverrides(const CellOptions& options, ScenarioConfig* scenario);

// The cell of the run with `seed`: one seed drives every random choice, so `seed` places the
// objects, unless the overrides of `options` fixed the placement (`--set objects.seed=N`).
twin::CellConfig CellForSeed(const twin::CellConfig& base, const CellOptions& options,
                             std::uint64_t seed);

// Checks, before a run's first step, that `cell` has the camera `camera` that `key` (the file and
// key that chose it) names; throws twin::ConfigError naming both and the cell file otherwise.
void RequireCamera(const twin::Cell& cell, const std::string& camera, const std::string& key);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CELL_OPTIONS_H_
