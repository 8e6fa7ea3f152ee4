#include "app/view_command.h"

#include <algorithm>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/batch.h"
#include "app/scenario/scenario_config.h"
#include "app/scenario/scenario_run.h"
#include "app/scenario_command.h"
#include "app/video/video_options.h"
#include "app/video/viewer.h"
#include "planning/yaml_format.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

struct ViewOptions {
  ScenarioCommandOptions scenario;
  std::string size = "1280x720";
  video::ViewerOptions viewer;
};

void RunView(ViewOptions options) {
  const BatchOptions& batch = options.scenario.batch;
  if (batch.runs != 1 || batch.jobs != 1 || !batch.shard.empty()) {
    throw BatchOptionError(
        "conchrc view plays one run: --runs, --jobs and --shard are for "
        "`conchrc run`");
  }
  video::ParseVideoSize(options.size, &options.viewer.width, &options.viewer.height);
  // the window first: without a display this fails at once, before anything is built
  auto viewer = std::make_unique<video::Viewer>(options.viewer);

  const LoadedScenario loaded = LoadScenario(options.scenario);
  const ScenarioConfig& scenario = loaded.scenario;
  const twin::CellConfig& base_cell = loaded.base_cell;
  if (!options.viewer.camera.empty()) {
    video::VideoOptions camera;  // the --video-camera check, for --camera
    camera.cameras = options.viewer.camera;
    try {
      video::ResolveVideoOptions(camera, twin::Cell::Build(base_cell).model());
    } catch (const video::VideoOptionError& error) {
      std::string message = error.what();
      throw video::VideoOptionError("--camera" + message.substr(message.find(' ')));
    }
  }
  BatchSetup setup = ScenarioBatchSetup(options.scenario, loaded);
  setup.config["viewer"] = true;
  RunBatch(
      batch, setup,
      [&](std::uint64_t seed, report::PlanningMode mode, report::RunRecorder& recorder) {
        const twin::CellConfig cell_config = CellForSeed(base_cell, options.scenario.cell, seed);
        const twin::Cell cell = twin::Cell::Build(cell_config);
        const planning::Model graphs =
            planning::LoadModel(scenario.GraphFor(mode), static_cast<int>(cell.objects().size()));
        viewer->SetGraphs(graphs);
        viewer->SetTextures(&cell.textures());
        const RunOutcome outcome =
            RunScenario(cell, scenario, seed, mode, recorder, {}, viewer.get());
        std::printf("%s seed %llu: %s after %.2f s simulated%s%s\n", report::ToString(mode).c_str(),
                    static_cast<unsigned long long>(seed), outcome.status.c_str(), outcome.total,
                    outcome.reason.empty() ? "" : ": ", outcome.reason.c_str());
      });
}

}  // namespace

void RegisterViewCommand(CLI::App& app) {
  auto options = std::make_shared<ViewOptions>();
  CLI::App* command = app.add_subcommand(
      "view", "play the scenario in a window (GLFW) as it runs; headless: run --video");
  AddScenarioCommandOptions(command, &options->scenario, /*allow_both=*/false);
  command->add_option("--window", options->size, "window size WxH")->capture_default_str();
  command
      ->add_option("--real-time-factor", options->viewer.real_time_factor,
                   "simulated seconds per wall second at the start ([ and ] change it)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--camera", options->viewer.camera,
                      "model camera shown first (default: the free, mouse-driven camera)");
  command->add_flag("--paused", options->viewer.paused, "start paused (space resumes)");
  command->add_flag("--no-overlay{false}", options->viewer.overlay, "start without the overlay");
  command->callback([options] { RunView(*options); });
}

}  // namespace conchrc::app
