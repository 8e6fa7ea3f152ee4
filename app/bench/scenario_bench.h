// The `scenario` benchmark of `conchrc bench` (app/bench_command.h): the default run beside the
// bare stepping of the same cell.
#ifndef CONCHRC_APP_BENCH_SCENARIO_BENCH_H_
#define CONCHRC_APP_BENCH_SCENARIO_BENCH_H_

#include <nlohmann/json.hpp>

#include "app/bench/bench_options.h"
#include "twin/cell.h"

namespace conchrc::app::bench {

// The "scenario" JSON object, side by side in one bench run so the ratios are of one machine
// state: `conchrc run` in a child (its own wall, CPU and peak memory), the twin's physics loop
// (PhysicsLoop::Step, as `run --physics-only`) on `cell` in this process, and mujoco-testspeed
// on the cell's export. Each side as seconds of wall and CPU per simulated second; the
// scenario's overhead is its figure over the bare loop's. With --quick the run stops at 2 s.
nlohmann::json Scenario(const BenchOptions& options, const twin::Cell& cell);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_SCENARIO_BENCH_H_
