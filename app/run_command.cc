#include "app/run_command.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/batch.h"
#include "app/cli_checks.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_run.h"
#include "app/scenario_command.h"
#include "app/signals.h"
#include "app/video/video_batch.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::app {
namespace {

struct RunOptions {
  ScenarioCommandOptions scenario;
  double duration = 10.0;  // simulated seconds (physics-only run)
  bool physics_only = false;
  video::VideoOptions video;  // --video... (app/video/video_options.h)
};

// [s] the longest physics-only run: about 11.6 simulated days
constexpr double kMaxDuration = 1e6;

// Steps the assembled cell at its home keyframe and reports the physics speed: the baseline every
// scenario run builds on.
void RunPhysics(const RunOptions& options) {
  const auto build_start = std::chrono::steady_clock::now();
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.scenario.cell));
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  twin::PhysicsLoop loop(cell);
  const auto start = std::chrono::steady_clock::now();
  // Stepped in slices of one simulated second (the same steps as one StepFor): a progress line
  // every 10 s of wall time, and a stop request (SIGINT, SIGTERM) ends it after the slice.
  const double end = loop.time() + options.duration - 0.5 * cell.model().opt.timestep;
  bool clean = true;
  auto last_line = start;
  while (clean && loop.time() < end && !StopRequested()) {
    while (clean && loop.time() < std::min(end, std::floor(loop.time()) + 1.0)) clean = loop.Step();
    const auto now = std::chrono::steady_clock::now();
    if (now - last_line >= std::chrono::seconds(10)) {
      last_line = now;
      const double elapsed = std::chrono::duration<double>(now - start).count();
      std::printf("simulated %.0f of %.0f s, %.2fx real time\n", loop.time(), options.duration,
                  loop.time() / elapsed);
      std::fflush(stdout);
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const mjModel& m = cell.model();
  std::printf("cell %s: %d bodies, %d dofs, %d actuators, %zu objects (built in %.2f s)\n",
              cell.config().source.c_str(), m.nbody, m.nv, m.nu, cell.objects().size(),
              build_seconds);
  std::printf("simulated %.3f s in %lld steps of %.4f s, wall %.3f s\n", loop.time(), loop.steps(),
              m.opt.timestep, wall);
  std::printf("steps per second %.0f, real-time factor %.2f\n",
              static_cast<double>(loop.steps()) / wall, loop.time() / wall);
  if (!clean) throw std::runtime_error("MuJoCo warning during the run: " + loop.warnings());
  if (StopRequested()) {
    throw ExitStatus(kExitSignalBase + StopSignal(),
                     "interrupted by signal " + std::to_string(StopSignal()));
  }
}

void RunScenarios(const RunOptions& options) {
  const LoadedScenario loaded = LoadScenario(options.scenario);
  const ScenarioConfig& scenario = loaded.scenario;
  const twin::CellConfig& base_cell = loaded.base_cell;
  const BatchSetup setup = ScenarioBatchSetup(options.scenario, loaded);
  // --video is checked once, before any run starts or any file is made
  video::VideoBatch videos(options.video, base_cell, options.scenario.batch.runs, setup.modes,
                           scenario);
  const bool terminal = isatty(STDOUT_FILENO) != 0;
  const BatchResult result = RunBatch(
      options.scenario.batch, setup,
      [&](std::uint64_t seed, report::PlanningMode mode, report::RunRecorder& recorder) {
        const twin::CellConfig cell_config = CellForSeed(base_cell, options.scenario.cell, seed);
        const twin::Cell cell = twin::Cell::Build(cell_config);
        // everything the run needs is checked before its first step (issue 20: an unknown
        // camera was found 5.7 s into the run)
        RequireCamera(cell, scenario.inspection_camera, scenario.source + ": inspection.camera");
        const ProgressFn progress = [&](int done, int total, double t, double rtf) {
          if (terminal) {
            std::printf("\r%s seed %llu: %d/%d objects, %.0f s simulated, %.1fx real time ",
                        report::ToString(mode).c_str(), static_cast<unsigned long long>(seed), done,
                        total, t, rtf);
          } else {
            std::printf("%s seed %llu: %d/%d objects, %.0f s simulated, %.1fx real time\n",
                        report::ToString(mode).c_str(), static_cast<unsigned long long>(seed), done,
                        total, t, rtf);
          }
          std::fflush(stdout);
        };
        std::unique_ptr<video::RunVideo> recording = videos.Open(seed, mode, cell);
        const RunOutcome outcome =
            RunScenario(cell, scenario, seed, mode, recorder, progress, recording.get());
        videos.Finish(std::move(recording), seed, mode);
        std::printf(
            "%s%s seed %llu: %s after %.2f s simulated (%.1f s wall, %.1fx real "
            "time)%s%s\n",
            terminal ? "\r" : "", report::ToString(mode).c_str(),
            static_cast<unsigned long long>(seed), outcome.status.c_str(), outcome.total,
            outcome.wall, outcome.wall > 0 ? outcome.total / outcome.wall : 0.0,
            outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
      });
  videos.AddToManifest(result.folder);
  // exit 3 when a run stalled or ended unsorted, 128 + N when signal N stopped the batch
  // (app/signals.h)
  ThrowUnlessEveryRunCompleted(result.summary);
}

}  // namespace

void RegisterRunCommand(CLI::App& app, std::vector<std::string> arguments) {
  auto options = std::make_shared<RunOptions>();
  options->scenario.arguments = std::move(arguments);
  CLI::App* command = app.add_subcommand("run", "run the headless full-cell simulation");
  AddScenarioCommandOptions(command, &options->scenario, /*allow_both=*/true);
  video::AddVideoOptions(command, &options->video);
  command
      ->add_option("--duration", options->duration,
                   "simulated seconds of a physics-only run (at most 1e6)")
      ->check(PositiveNumber());
  command->add_flag("--physics-only", options->physics_only,
                    "step the cell at its home pose and report the physics speed");
  command->footer(
      "Exit codes: 0 every run completed; 2 bad input (a file, a key, a flag); 3 every run "
      "ended but at least one stalled (no cooperation path left, no progress or out of "
      "simulated time) or ended unsorted (its graph solved with an object not in its box); "
      "summary.json says why; 130 / 143 stopped by SIGINT / SIGTERM: the run "
      "ended at the next step with status interrupted and its folder written (a second signal "
      "exits at once); 1 internal error.");
  command->callback([options] {
    InstallStopHandlers();
    // NaN passes CLI11's PositiveNumber; 1e9 s would run for years (issue 20)
    if (!(options->duration > 0 && options->duration <= kMaxDuration)) {
      std::ostringstream message;
      message << "--duration " << options->duration
              << ": expected simulated seconds above 0 and at most " << kMaxDuration;
      throw std::invalid_argument(message.str());
    }
    if (options->physics_only) {
      RunPhysics(*options);
    } else {
      RunScenarios(*options);
    }
  });
}

}  // namespace conchrc::app
