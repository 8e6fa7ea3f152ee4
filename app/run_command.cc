#include "app/run_command.h"

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "app/cell_options.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::app {
namespace {

struct RunOptions {
  CellOptions cell;
  double duration = 10.0;  // simulated seconds (physics-only run)
  bool physics_only = false;
};

// Steps the assembled cell at its home keyframe and reports the physics speed: the baseline every
// scenario run builds on.
void RunPhysics(const RunOptions& options) {
  const auto build_start = std::chrono::steady_clock::now();
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(options.cell));
  const double build_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - build_start).count();
  twin::PhysicsLoop loop(cell);
  const auto start = std::chrono::steady_clock::now();
  const bool clean = loop.StepFor(options.duration);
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
}

}  // namespace

void RegisterRunCommand(CLI::App& app) {
  auto options = std::make_shared<RunOptions>();
  CLI::App* command = app.add_subcommand("run", "run the headless full-cell simulation");
  AddCellOptions(command, &options->cell);
  command->add_option("--duration", options->duration, "simulated seconds of a physics-only run")
      ->check(CLI::PositiveNumber);
  command->add_flag("--physics-only", options->physics_only,
                    "step the cell at its home pose and report the physics speed");
  command->callback([options] { RunPhysics(*options); });
}

}  // namespace conchrc::app
