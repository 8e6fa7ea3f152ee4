// One run of the inspection scenario (one seed, one mode): the concurrent planners drive the
// robots' execution layer and the simulated operator inside the physics loop, perception closes
// the loop (inspection views, wrist-IMU gestures), and every event goes to the run recorder.
#ifndef CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_
#define CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_

#include <cstdint>
#include <functional>
#include <string>

#include "app/report/run_recorder.h"
#include "app/scenario/scenario_config.h"
#include "twin/cell.h"

namespace conchrc::app {

struct RunOutcome {
  bool completed = false;  // the termination layer's root was met
  std::string status;      // completed | stalled
  std::string reason;      // why it stopped when stalled
  double total = 0.0;      // simulated seconds
  double wall = 0.0;       // wall-clock seconds of the whole run
  long long steps = 0;     // physics steps
};

// Progress for a terminal or a log: objects done, simulated time, real-time factor.
using ProgressFn =
    std::function<void(int objects_done, int objects, double sim_time, double real_time_factor)>;

// Runs the scenario on `cell` (whose objects and labels it inspects) in `mode` ("concurrent" or
// "sequential"), every random choice drawn from `seed`. Bad configuration throws
// std::invalid_argument; a run that cannot finish ends as stalled with a reason, never hangs.
RunOutcome RunScenario(const twin::Cell& cell, const ScenarioConfig& config, std::uint64_t seed,
                       const std::string& mode, report::RunRecorder& recorder,
                       const ProgressFn& progress = {});

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_
