// `conchrc model --export DIR` and `conchrc render --camera NAME --out FILE`.
#ifndef CONCHRC_APP_CELL_COMMANDS_H_
#define CONCHRC_APP_CELL_COMMANDS_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

void RegisterModelCommand(CLI::App& app);
void RegisterRenderCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CELL_COMMANDS_H_
