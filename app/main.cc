// The `conchrc` command line. Each subcommand lives in its own app/*_command.cc and registers
// itself here. Exit codes: 0 success, 1 internal failure, 2 bad input (a file, a key, a flag).
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "app/bench_command.h"
#include "app/calibrate_command.h"
#include "app/cell_commands.h"
#include "app/graph_command.h"
#include "app/har_command.h"
#include "app/merge_command.h"
#include "app/perception_command.h"
#include "app/run_command.h"
#include "app/signals.h"
#include "app/view_command.h"
#ifdef CONCHRC_WITH_ROS
#include "app/bridge_command.h"
#include "app/serve_ros_command.h"
#endif

int main(int argc, char** argv) {
  CLI::App app{"conchrc: digital twin for concurrent human-robot collaboration (ConcHRC)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", CONCHRC_VERSION);
  conchrc::app::RegisterRunCommand(app, std::vector<std::string>(argv + 1, argv + argc));
  conchrc::app::RegisterModelCommand(app);
  conchrc::app::RegisterRenderCommand(app);
  conchrc::app::RegisterGraphCommand(app);
  conchrc::app::RegisterHarCommand(app);
  conchrc::app::RegisterMergeCommand(app);
  conchrc::app::RegisterPerceptionCommand(app);
  conchrc::app::RegisterBenchCommand(app);
  conchrc::app::RegisterViewCommand(app);
  conchrc::app::RegisterCalibrateCommand(app);
#ifdef CONCHRC_WITH_ROS
  conchrc::app::RegisterServeRosCommand(app);
  conchrc::app::RegisterBridgeCommand(app, std::vector<std::string>(argv + 1, argv + argc));
#endif

  return conchrc::app::RunToExitCode(app, "conchrc", [&] { app.parse(argc, argv); });
}
