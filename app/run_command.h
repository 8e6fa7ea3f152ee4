// `conchrc run`: the headless full-cell simulation.
#ifndef CONCHRC_APP_RUN_COMMAND_H_
#define CONCHRC_APP_RUN_COMMAND_H_

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace conchrc::app {

// `arguments` are argv[1...] of this process: a batch with --jobs > 1 re-runs the executable with
// them for each seed.
void RegisterRunCommand(CLI::App& app, std::vector<std::string> arguments);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_RUN_COMMAND_H_
