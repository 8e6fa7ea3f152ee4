// The `conchrc` command line. Each subcommand lives in its own app/*_command.cc and registers
// itself here. Exit codes: 0 success, 1 internal failure, 2 bad input (a file, a key, a flag).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/bench_command.h"
#include "app/cell_commands.h"
#include "app/graph_command.h"
#include "app/har_command.h"
#include "app/merge_command.h"
#include "app/perception_command.h"
#include "app/run_command.h"
#include "app/view_command.h"
#include "app/signals.h"

namespace {

constexpr int kExitInternal = 1;
constexpr int kExitBadInput = 2;

}  // namespace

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

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& error) {
    // CLI11 returns 0 for --help and --version; every real parse error is bad input.
    const int code = app.exit(error);
    return code == 0 ? 0 : kExitBadInput;
  } catch (const conchrc::app::ExitStatus& status) {
    // The command did its work but must not exit 0 (a stalled or interrupted run: 3, 128 + N).
    if (*status.what() != '\0') std::cerr << "conchrc: " << status.what() << '\n';
    return status.code();
  } catch (const std::invalid_argument& error) {
    // Project convention: every bad-input error derives from std::invalid_argument and its
    // message already names the file, line or key and what was expected.
    std::cerr << "conchrc: " << error.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << "conchrc: internal error: " << error.what() << '\n';
    return kExitInternal;
  }
  return 0;
}
