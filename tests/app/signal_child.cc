// The executable the signal tests fork: `app_signal_child <batch flags>` runs synthetic runs
// through app::RunBatch, the same code path as `conchrc run`, with the stop handlers of
// app/signals.h installed. Each run emits one event per "step" (1 ms of wall time, 0.01 s
// simulated) until a stop is requested, then ends as interrupted, exactly as the scenario loop
// does; `--steps N` instead ends after N steps, as completed or as `--finish-as` says. Each process
// writes its pid into
// <--out>/pid, so a test can see that its children are gone.
#include <time.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "app/batch.h"
#include "app/signals.h"

int main(int argc, char** argv) {
  CLI::App app{"synthetic stoppable batch child for app_reliability_tests"};
  conchrc::app::BatchOptions options;
  long long steps = -1;                 // < 0: until stopped
  std::string finish_as = "completed";  // the status of a run that was not stopped
  conchrc::app::AddBatchOptions(&app, &options);
  app.add_option("--steps", steps);
  app.add_option("--finish-as", finish_as);
  return conchrc::app::RunToExitCode(app, "app_signal_child", [&] {
    app.parse(argc, argv);
    conchrc::app::InstallStopHandlers();
    conchrc::app::BatchSetup setup;
    setup.config = {{"synthetic", "signal_child"}};
    setup.arguments.assign(argv + 1, argv + argc);
    const conchrc::app::BatchResult result = conchrc::app::RunBatch(
        options, setup,
        [&](std::uint64_t seed, conchrc::report::PlanningMode mode,
            conchrc::report::RunRecorder& recorder) {
          std::ofstream(recorder.folder() / "pid") << ::getpid() << '\n';
          recorder.Event({{"t", 0.0},
                          {"type", "run_started"},
                          {"mode", conchrc::report::ToString(mode)},
                          {"seed", seed},
                          {"objects", nlohmann::json::array()}});
          double t = 0.0;
          bool interrupted = false;
          for (long long step = 0; steps < 0 || step < steps; ++step) {
            if (conchrc::app::StopRequested()) {
              interrupted = true;
              break;
            }
            const timespec pause = {0, 1'000'000};
            ::nanosleep(&pause, nullptr);
            t += 0.01;
            if (step % 100 == 0) recorder.Event({{"t", t}, {"type", "tick"}});
          }
          recorder.Event({{"t", t},
                          {"type", "run_finished"},
                          {"total", t},
                          {"status", interrupted ? "interrupted" : finish_as},
                          {"reason", interrupted ? "stopped by signal" : ""}});
        });
    conchrc::app::ThrowUnlessEveryRunCompleted(result.summary);
  });
}
