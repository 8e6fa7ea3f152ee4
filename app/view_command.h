// `conchrc view`: the scenario in a live window (app/video/viewer.h), with the options of
// `conchrc run` for one run (--scenario, --mode, --seed, --set, --cell, --out, --force).
#ifndef CONCHRC_APP_VIEW_COMMAND_H_
#define CONCHRC_APP_VIEW_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

void RegisterViewCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_VIEW_COMMAND_H_
