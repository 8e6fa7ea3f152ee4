// The executable the --jobs tests fork: `app_batch_child [--mode concurrent|sequential|both]
// <batch flags>` runs synthetic runs (tests/include/synthetic_run.h) through app::RunBatch, the
// same code path as `conchrc run`, so a child writes a real run folder.
#include <CLI/CLI.hpp>
#include <iostream>
#include <stdexcept>

#include "app/batch.h"
#include "app/signals.h"
#include "synthetic_run.h"

int main(int argc, char** argv) {
  CLI::App app{"synthetic batch child for app_tests"};
  conchrc::app::BatchOptions options;
  std::string mode = "concurrent";
  int objects = 3;
  conchrc::app::AddBatchOptions(&app, &options);
  app.add_option("--mode", mode)->check(CLI::IsMember({"concurrent", "sequential", "both"}));
  app.add_option("--objects", objects);
  return conchrc::app::RunToExitCode(app, "app_batch_child", [&] {
    app.parse(argc, argv);
    conchrc::app::BatchSetup setup;
    if (mode == "both") {
      setup.modes = {conchrc::report::PlanningMode::kConcurrent,
                     conchrc::report::PlanningMode::kSequential};
    } else {
      setup.modes = {*conchrc::report::ParsePlanningMode(mode)};
    }
    setup.config = {{"mode", mode}, {"objects", objects}};
    setup.arguments.assign(argv + 1, argv + argc);
    conchrc::app::RunBatch(options, setup,
                           [objects](std::uint64_t seed, conchrc::report::PlanningMode run_mode,
                                     conchrc::report::RunRecorder& recorder) {
                             conchrc::testing::SyntheticRun(seed, run_mode, recorder, objects);
                           });
  });
}
