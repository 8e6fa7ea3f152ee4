// The child processes the benchmarks of `conchrc bench` compare against: mujoco-testspeed on the
// cell's export, and the default `conchrc run` (this executable) in a child of its own.
#ifndef CONCHRC_APP_BENCH_REFERENCE_RUNS_H_
#define CONCHRC_APP_BENCH_REFERENCE_RUNS_H_

#include <filesystem>
#include <string>

#include "app/bench/mujoco_samples.h"
#include "app/bench/process.h"
#include "twin/cell.h"

namespace conchrc::app::bench {

// The cell exported into `folder` with a keyframe `test` copied from `home` (mujoco-testspeed
// starts from a keyframe of that name); returns the model file to give it.
std::filesystem::path ExportForTestspeed(const twin::Cell& cell,
                                         const std::filesystem::path& folder);

// One `mujoco-testspeed MODEL STEPS 1 0 0` (1 thread, no control noise, no profiler), parsed.
// Throws std::runtime_error with its output when it fails.
TestspeedResult RunTestspeed(const std::string& testspeed, const std::filesystem::path& model_file,
                             long steps);

// The default `conchrc run --out FOLDER` in a child, stopped at `max_time` simulated seconds
// when that is positive (it then ends as stalled: exit 3, app/signals.h, its folder written).
// Its standard error goes to FOLDER.err; `what` names the benchmark in the progress line.
// Throws std::runtime_error with the end of its standard error when it fails.
ProcessResult RunDefaultRun(const std::filesystem::path& folder, double max_time,
                            const std::string& what);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_REFERENCE_RUNS_H_
