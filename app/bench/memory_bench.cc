#include "app/bench/memory_bench.h"

#include "app/bench/measurement.h"
#include "app/bench/reference_runs.h"

namespace conchrc::app::bench {

using nlohmann::json;

json Memory(const BenchOptions& options) {
  ScratchDir scratch;
  // --quick: the same default run, stopped after 1 s of simulated time
  const ProcessResult run =
      RunDefaultRun(scratch.path() / "run", options.quick ? 1.0 : 0.0, "memory");
  return {{"benchmark", "memory"},
          {"quick", options.quick},
          {"command",
           options.quick ? "conchrc run --out DIR --set max_time=1" : "conchrc run --out DIR"},
          {"peak_rss_mib", static_cast<double>(run.max_rss_kib) / 1024.0},
          {"wall_s", run.wall_seconds},
          {"cpu_s", run.cpu_seconds}};
}

}  // namespace conchrc::app::bench
