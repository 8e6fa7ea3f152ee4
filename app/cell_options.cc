#include "app/cell_options.h"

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

}  // namespace conchrc::app
