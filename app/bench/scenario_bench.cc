#include "app/bench/scenario_bench.h"

#include <filesystem>
#include <string>

#include "app/bench/measurement.h"
#include "app/bench/physics_bench.h"
#include "app/bench/process.h"
#include "app/bench/reference_runs.h"

namespace conchrc::app::bench {

namespace fs = std::filesystem;
using nlohmann::json;

json Scenario(const BenchOptions& options, const twin::Cell& cell) {
  ScratchDir scratch;
  const fs::path folder = scratch.path() / "run";
  const ProcessResult run = RunDefaultRun(folder, options.quick ? 2.0 : 0.0, "scenario");
  const json summary = json::parse(ReadFile(folder / "summary.json"));
  const json& first = summary.at("runs").at(0);
  // a --quick run stops at its time limit, where its makespan is not written
  const double simulated = options.quick ? 2.0 : first.at("makespan").get<double>();

  const double dt = cell.model().opt.timestep;
  const long steps = options.quick ? 200 : 20000;
  Progress("scenario: the bare physics loop, " + std::to_string(steps) + " steps");
  const double cpu_before = ProcessCpuSeconds();
  const StepFigures loop = TwinLoop(cell, steps);
  const double loop_cpu_per_step = (ProcessCpuSeconds() - cpu_before) / static_cast<double>(steps);
  const double loop_wall_per_sim = loop.ms_per_step * 1e-3 / dt;

  json out = {
      {"benchmark", "scenario"},
      {"quick", options.quick},
      {"command",
       options.quick ? "conchrc run --out DIR --set max_time=2" : "conchrc run --out DIR"},
      {"status", first.value("status", "")},
      {"simulated_s", simulated},
      {"wall_s", run.wall_seconds},
      {"cpu_s", run.cpu_seconds},
      {"real_time_factor", simulated / run.wall_seconds},
      {"real_time_factor_cpu", simulated / run.cpu_seconds},
      {"peak_rss_mib", static_cast<double>(run.max_rss_kib) / 1024.0},
      {"bare_loop_steps", steps},
      {"bare_loop_real_time_factor", 1.0 / loop_wall_per_sim},
      {"bare_loop_real_time_factor_cpu", dt / loop_cpu_per_step},
      {"overhead_vs_bare_loop", (run.wall_seconds / simulated) / loop_wall_per_sim},
      {"overhead_vs_bare_loop_cpu", (run.cpu_seconds / simulated) / (loop_cpu_per_step / dt)}};
  const std::string testspeed = FindOnPath("mujoco-testspeed");
  if (testspeed.empty()) {
    out["reference"] =
        "missing: mujoco-testspeed not found on PATH (Debian package libmujoco-samples)";
    return out;
  }
  Progress("scenario: mujoco-testspeed, " + std::to_string(steps) + " steps");
  const double testspeed_wall_per_sim =
      RunTestspeed(testspeed, ExportForTestspeed(cell, scratch.path() / "cell"), steps)
          .ms_per_step *
      1e-3 / dt;
  out["reference"] = "mujoco-testspeed";
  out["testspeed_real_time_factor"] = 1.0 / testspeed_wall_per_sim;
  out["overhead_vs_testspeed"] = (run.wall_seconds / simulated) / testspeed_wall_per_sim;
  return out;
}

}  // namespace conchrc::app::bench
