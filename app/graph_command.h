// `conchrc graph check|dot|play`: validate, draw and try AND/OR graph models by hand.
#ifndef CONCHRC_APP_GRAPH_COMMAND_H_
#define CONCHRC_APP_GRAPH_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

// Adds the `graph` subcommand and its three subcommands to `app`. Bad input throws an exception
// derived from std::invalid_argument (exit code 2 in main).
void RegisterGraphCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_GRAPH_COMMAND_H_
