// Options every cell-using subcommand shares: which cell file, and key=value overrides.
#ifndef CONCHRC_APP_CELL_OPTIONS_H_
#define CONCHRC_APP_CELL_OPTIONS_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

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

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CELL_OPTIONS_H_
