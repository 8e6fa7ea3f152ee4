// One in-process run of the shipped cell and the default scenario with the run's own faults off
// (grasp failures, drops, sloppy gestures, the operator's deviations), so a test sees the nominal
// paths; its events kept in memory. Shared by the scenario tests that read a whole run.
#ifndef CONCHRC_TESTS_SCENARIO_FAULT_FREE_RUN_H_
#define CONCHRC_TESTS_SCENARIO_FAULT_FREE_RUN_H_

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/run_recorder.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_run.h"
#include "temp_folder.h"
#include "twin/cell.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {

struct RecordedRun {
  RunOutcome outcome;
  std::vector<nlohmann::json> events;
};

// `labels`: the objects' labels in order; `overrides` and `cell_overrides`: scenario and cell
// keys set after the faults are turned off ("key=value"), e.g. to turn one back on.
inline RecordedRun RunFaultFree(const std::vector<std::string>& labels, std::uint64_t seed,
                                report::PlanningMode mode,
                                const std::vector<std::string>& overrides = {},
                                const std::vector<std::string>& cell_overrides = {}) {
  twin::CellConfig cell_config = twin::LoadCellConfig(twin::DefaultCellPath());
  std::string list;
  for (const std::string& label : labels) list += (list.empty() ? "" : ",") + label;
  twin::ApplyOverride(&cell_config, "objects.labels=" + list);
  for (const std::string& assignment : cell_overrides) {
    twin::ApplyOverride(&cell_config, assignment);
  }
  cell_config.objects.seed = seed;
  const twin::Cell cell = twin::Cell::Build(cell_config);
  ScenarioConfig config = LoadScenarioConfig("");
  for (const char* fault : {"faults.youbot_grasp_failure=0", "faults.youbot_drop=0",
                            "faults.sloppy_gesture=0", "operator.deviation=0"}) {
    ApplyScenarioOverride(&config, fault);
  }
  for (const std::string& assignment : overrides) ApplyScenarioOverride(&config, assignment);
  const testing::TempFolder folder;
  RecordedRun run;
  report::RunRecorder recorder(folder.path(), "events.jsonl", seed, mode);
  run.outcome = RunScenario(cell, config, seed, mode, recorder);
  run.events = recorder.events();
  recorder.Finish();
  return run;
}

}  // namespace conchrc::app

#endif  // CONCHRC_TESTS_SCENARIO_FAULT_FREE_RUN_H_
