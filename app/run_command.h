// `conchrc run`: the headless full-cell simulation.
#ifndef CONCHRC_APP_RUN_COMMAND_H_
#define CONCHRC_APP_RUN_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

void RegisterRunCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_RUN_COMMAND_H_
