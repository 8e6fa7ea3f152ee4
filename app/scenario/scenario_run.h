// One run of the inspection scenario (one seed, one mode): the concurrent planners drive the
// robots' execution layer and the simulated operator inside the physics loop, perception closes
// the loop (inspection views, wrist-IMU gestures), and every event goes to the run recorder.
#ifndef CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_
#define CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_

#include <mujoco/mujoco.h>

#include <cstdint>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>

#include "app/report/run_recorder.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_loop.h"
#include "twin/cell.h"

namespace conchrc::app {

struct RunOutcome {
  bool completed = false;  // the termination layer's root was met
  std::string status;      // completed | stalled | interrupted (app/signals.h)
  std::string reason;      // why it stopped when stalled
  double total = 0.0;      // simulated seconds
  double wall = 0.0;       // wall-clock seconds of the whole run
  long long steps = 0;     // physics steps
};

// Progress for a terminal or a log: objects done, simulated time, real-time factor.
using ProgressFn =
    std::function<void(int objects_done, int objects, double sim_time, double real_time_factor)>;

// Watches a run without taking part in it (a video recorder, a live viewer). Called on the run's
// thread: OnStep once with the initial state and after every physics step, with the twin's own
// model (the loop's copy: welds switch in it) and data, kinematics as mj_step left them (those of
// the state before the step's integration); OnEvent with every event right after it is recorded.
// Neither may change the run; OnStep returns false to end the run early (stalled, with the
// reason "stopped by the observer"), e.g. when a viewer's window is closed.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  virtual bool OnStep(const mjModel& model, const mjData& data) = 0;
  virtual void OnEvent(const nlohmann::json& event) = 0;
};

// Runs the scenario on `cell` (whose objects and labels it inspects) in `mode`, every random choice
// drawn from `seed`, in the twin (twin_backend.h). Bad configuration throws std::invalid_argument;
// a run that cannot finish ends as stalled with a reason, never hangs.
RunOutcome RunScenario(const twin::Cell& cell, const ScenarioConfig& config, std::uint64_t seed,
                       report::PlanningMode mode, report::RunRecorder& recorder,
                       const ProgressFn& progress = {}, RunObserver* observer = nullptr);

// The same run over `backend` (the twin's, or the real cell's: app/bridge_backend.h), whose
// loop's cell is the one inspected. While the loop pauses (LoopStatus::kPaused) nothing of the
// scenario runs: no sensing, no acknowledgements, no plans, and the pause does not count as a
// stall; its start and end are `paused` and `resumed` events. The observer's OnStep sees every
// step.
RunOutcome RunScenario(ScenarioBackend& backend, const ScenarioConfig& config, std::uint64_t seed,
                       report::PlanningMode mode, report::RunRecorder& recorder,
                       const ProgressFn& progress = {}, RunObserver* observer = nullptr);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_SCENARIO_RUN_H_
