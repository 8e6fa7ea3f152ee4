#include "app/scenario_command.h"

#include "app/report/planning_mode.h"

namespace conchrc::app {

void AddScenarioCommandOptions(CLI::App* command, ScenarioCommandOptions* options,
                               bool allow_both) {
  AddCellOptions(command, &options->cell);
  command->add_option("--scenario", options->scenario_file,
                      "scenario file (YAML); default: the shipped inspection scenario");
  std::vector<std::string> names = {"concurrent", "sequential"};
  if (allow_both) names.push_back("both");
  command
      ->add_option(
          "--mode", options->mode,
          std::string(allow_both ? "concurrent, sequential or both" : "concurrent or sequential") +
              " (default: the scenario file's mode)")
      ->check(CLI::IsMember(names));
  AddBatchOptions(command, &options->batch);
}

LoadedScenario LoadScenario(const ScenarioCommandOptions& options) {
  LoadedScenario loaded;
  loaded.scenario = LoadScenarioConfig(options.scenario_file);
  loaded.cell_options = SplitScenarioOverrides(options.cell, &loaded.scenario);
  loaded.base_cell = ResolveCellConfig(loaded.cell_options);
  return loaded;
}

BatchSetup ScenarioBatchSetup(const ScenarioCommandOptions& options, const LoadedScenario& loaded) {
  BatchSetup setup;
  setup.modes = ModesFor(options.mode, loaded.scenario);
  setup.config = {
      {"scenario", ToJson(loaded.scenario)},
      {"cell", loaded.base_cell.source},
      {"cell_overrides", loaded.cell_options.overrides},
      {"mode", options.mode.empty() ? report::ToString(loaded.scenario.mode) : options.mode}};
  setup.arguments = options.arguments;
  return setup;
}

}  // namespace conchrc::app
