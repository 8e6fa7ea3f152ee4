#include "app/serve_ros_command.h"

#include <iostream>
#include <memory>
#include <string>

#include "app/cell_options.h"
#include "app/cli_checks.h"
#include "app/scenario/scenario_config.h"
#include "app/serve_ros_operator.h"
#include "app/signals.h"
#include "bridge/bridge_config.h"
#include "bridge/serve_ros.h"
#include "twin/cell.h"

namespace conchrc::app {
namespace {

struct ServeRosCommandOptions {
  CellOptions cell;
  std::string bridge_file;  // empty: models/bridge/paper_cell.yaml
  bridge::ServeRosOptions serve;
  double real_time_factor = 0.0;  // 0: the bridge file's
  bool no_camera = false;
  bool simulated_operator = false;  // --operator
  std::string scenario_file;        // the operator's parameters
};

void RunServeRos(const ServeRosCommandOptions& options) {
  const std::string path = options.bridge_file.empty()
                               ? bridge::DefaultBridgeConfigPath(twin::DefaultModelsDir())
                               : options.bridge_file;
  bridge::BridgeConfig config = bridge::LoadBridgeConfig(path);
  if (options.real_time_factor > 0.0) config.real_time_factor = options.real_time_factor;
  ScenarioConfig scenario = LoadScenarioConfig(options.scenario_file);
  const CellOptions cell_options =
      options.simulated_operator ? SplitScenarioOverrides(options.cell, &scenario) : options.cell;
  const twin::Cell cell = twin::Cell::Build(ResolveCellConfig(cell_options));
  std::unique_ptr<ServeRosOperator> simulated;
  if (options.simulated_operator) {
    simulated = std::make_unique<ServeRosOperator>(scenario, options.serve.seed);
  }
  bridge::ServeRosOptions serve = options.serve;
  serve.camera = !options.no_camera;
  InstallStopHandlers();
  std::cerr << "serve-ros: serving the twin (" << path << ", real-time factor "
            << config.real_time_factor << ")\n";
  const bridge::ServeRosStats stats = bridge::ServeRos(
      cell, config, serve, [] { return StopRequested(); }, simulated.get());
  std::cerr << "serve-ros: " << stats.simulated_seconds << " s simulated in " << stats.wall_seconds
            << " s wall, " << stats.steps << " steps; commands " << stats.commands_accepted
            << " accepted, " << stats.commands_rejected << " rejected, " << stats.frames_malformed
            << " malformed frames dropped; " << stats.joint_states_published << " joint states, "
            << stats.images_published << " images published; grasps held " << stats.grasp_holds
            << ", released " << stats.grasp_releases << "; " << stats.behind_seconds
            << " s wall behind the real-time factor, not made up\n";
}

}  // namespace

void RegisterServeRosCommand(CLI::App& app) {
  auto options = std::make_shared<ServeRosCommandOptions>();
  CLI::App* command = app.add_subcommand(
      "serve-ros",
      "run the twin behind the real robots' ROS 1 topics (Baxter, youBot, motion capture, the "
      "watch) on simulated time (/clock); ends on SIGINT/SIGTERM (exit 0) or after --duration");
  AddCellOptions(command, &options->cell);
  command->add_option("--bridge", options->bridge_file,
                      "bridge file (topics, joint names, rates, limits; default "
                      "models/bridge/paper_cell.yaml)");
  command
      ->add_option("--duration", options->serve.duration,
                   "simulated seconds to serve (default 0: until stopped)")
      ->check(FiniteNumberIn(0, 1e7));
  command
      ->add_option("--real-time-factor", options->real_time_factor,
                   "simulated seconds per wall second (default: the bridge file's)")
      ->check(FiniteNumberIn(1e-3, 100));
  command->add_option("--node-name", options->serve.node_name, "ROS node name");
  command->add_option("--seed", options->serve.seed, "seed of the watch's noise (default 1)");
  command->add_flag("--operator", options->simulated_operator,
                    "the simulated operator acts on `conchrc bridge`'s instructions "
                    "(/conchrc/operator/instruction, reports on /conchrc/operator/done)");
  command->add_option("--scenario", options->scenario_file,
                      "scenario file of the operator's parameters (with --operator; --set "
                      "takes its keys too)");
  command->add_flag("--no-camera", options->no_camera,
                    "do not render or publish the head camera (no EGL needed)");
  command->callback([options] { RunServeRos(*options); });
}

}  // namespace conchrc::app
