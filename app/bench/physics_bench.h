// The `physics` benchmark of `conchrc bench` (app/bench_command.h): the twin's physics loop
// against bare mj_step, in this process and by mujoco-testspeed.
#ifndef CONCHRC_APP_BENCH_PHYSICS_BENCH_H_
#define CONCHRC_APP_BENCH_PHYSICS_BENCH_H_

#include <nlohmann/json.hpp>

#include "app/bench/bench_options.h"
#include "twin/cell.h"

namespace conchrc::app::bench {

// Per-step figures of one timed stepping loop.
struct StepFigures {
  double ms_per_step = 0;  // wall time
  double contacts_per_step = 0;
  double constraints_per_step = 0;
};

// The twin's loop exactly as `conchrc run --physics-only` drives it (PhysicsLoop::Step: gravity
// compensation, the controller manager's ticks, the warning check) for `steps` steps from the
// cell's home state, plus the contact statistics mujoco-testspeed also gathers inside its timed
// loop. Throws std::runtime_error on a MuJoCo warning.
StepFigures TwinLoop(const twin::Cell& cell, long steps);

// Bare mj_step on a copy of the same model from the same home state, in this process.
StepFigures BareSteps(const twin::Cell& cell, long steps);

// The "physics_loop" JSON object: the fastest repetition of each side, alternated.
nlohmann::json Physics(const BenchOptions& options, const twin::Cell& cell);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_PHYSICS_BENCH_H_
