// The `memory` benchmark of `conchrc bench` (app/bench_command.h): the default run's peak
// resident memory.
#ifndef CONCHRC_APP_BENCH_MEMORY_BENCH_H_
#define CONCHRC_APP_BENCH_MEMORY_BENCH_H_

#include <nlohmann/json.hpp>

#include "app/bench/bench_options.h"

namespace conchrc::app::bench {

// The "memory" JSON object: peak RSS (wait4 ru_maxrss), wall and CPU time of `conchrc run`
// (default scenario) in a child process; with --quick the same run stopped after 1 s simulated.
nlohmann::json Memory(const BenchOptions& options);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_MEMORY_BENCH_H_
