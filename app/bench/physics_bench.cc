#include "app/bench/physics_bench.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include "app/bench/measurement.h"
#include "app/bench/process.h"
#include "app/bench/reference_runs.h"
#include "twin/mujoco_handles.h"
#include "twin/physics_loop.h"

namespace conchrc::app::bench {

using nlohmann::json;

StepFigures TwinLoop(const twin::Cell& cell, long steps) {
  twin::PhysicsLoop loop(cell);
  const mjData* d = loop.data();
  double contacts = 0, constraints = 0;
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    if (!loop.Step())
      throw std::runtime_error("MuJoCo warning in the twin loop: " + loop.warnings());
    contacts += d->ncon;
    constraints += d->nefc;
  }
  const double wall = Since(start);
  return {1e3 * wall / static_cast<double>(steps), contacts / static_cast<double>(steps),
          constraints / static_cast<double>(steps)};
}

StepFigures BareSteps(const twin::Cell& cell, long steps) {
  twin::MjModelPtr model(mj_copyModel(nullptr, &cell.model()));
  twin::MjDataPtr data = twin::MakeData(*model, cell.home_key());
  double contacts = 0, constraints = 0;
  const auto start = Clock::now();
  for (long i = 0; i < steps; ++i) {
    mj_step(model.get(), data.get());
    contacts += data->ncon;
    constraints += data->nefc;
  }
  const double wall = Since(start);
  return {1e3 * wall / static_cast<double>(steps), contacts / static_cast<double>(steps),
          constraints / static_cast<double>(steps)};
}

json Physics(const BenchOptions& options, const twin::Cell& cell) {
  const long steps = options.quick ? 200 : 20000;
  const int repetitions = Repetitions(options);
  ScratchDir scratch;
  const std::filesystem::path model_file = ExportForTestspeed(cell, scratch.path() / "cell");
  const std::string testspeed = FindOnPath("mujoco-testspeed");

  const double dt = cell.model().opt.timestep;
  json out = {{"benchmark", "physics_loop"},
              {"quick", options.quick},
              {"steps", steps},
              {"repetitions", repetitions},
              {"timestep_s", dt},
              {"simulated_s_per_repetition", static_cast<double>(steps) * dt},
              {"dofs", cell.model().nv}};
  StepFigures twin_best, bare_best;
  TestspeedResult reference_best;
  twin_best.ms_per_step = bare_best.ms_per_step = reference_best.ms_per_step = HUGE_VAL;
  for (int r = 0; r < repetitions; ++r) {
    Progress("physics: repetition " + std::to_string(r + 1) + "/" + std::to_string(repetitions));
    const StepFigures twin = TwinLoop(cell, steps);
    if (twin.ms_per_step < twin_best.ms_per_step) twin_best = twin;
    if (!testspeed.empty()) {
      const TestspeedResult reference = RunTestspeed(testspeed, model_file, steps);
      if (reference.ms_per_step < reference_best.ms_per_step) reference_best = reference;
    }
    const StepFigures bare = BareSteps(cell, steps);
    if (bare.ms_per_step < bare_best.ms_per_step) bare_best = bare;
  }
  out["twin_ms_per_step"] = twin_best.ms_per_step;
  out["twin_wall_s_per_simulated_s"] = twin_best.ms_per_step * 1e-3 / dt;
  out["twin_contacts_per_step"] = twin_best.contacts_per_step;
  out["twin_constraints_per_step"] = twin_best.constraints_per_step;
  out["bare_in_process_ms_per_step"] = bare_best.ms_per_step;
  out["ratio_vs_bare_in_process"] = twin_best.ms_per_step / bare_best.ms_per_step;
  if (testspeed.empty()) {
    out["reference"] =
        "missing: mujoco-testspeed not found on PATH (Debian package "
        "libmujoco-samples); twin figures only";
  } else {
    out["reference"] = "mujoco-testspeed";
    out["reference_command"] = "mujoco-testspeed testspeed.xml " + std::to_string(steps) + " 1 0 0";
    out["testspeed_ms_per_step"] = reference_best.ms_per_step;
    out["testspeed_wall_s_per_simulated_s"] = reference_best.ms_per_step * 1e-3 / dt;
    out["testspeed_contacts_per_step"] = reference_best.contacts_per_step;
    out["testspeed_constraints_per_step"] = reference_best.constraints_per_step;
    out["ratio"] = twin_best.ms_per_step / reference_best.ms_per_step;
  }
  return out;
}

}  // namespace conchrc::app::bench
