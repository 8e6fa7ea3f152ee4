// `conchrc har train DIR --out MODELS` and `conchrc har eval MODELS DIR`: Human Activity
// Recognition models trained from, and measured on, a wrist-accelerometer dataset folder
// (perception/accel_dataset.h describes the format).
#ifndef CONCHRC_APP_HAR_COMMAND_H_
#define CONCHRC_APP_HAR_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

// Adds the `har` subcommand and its `train` and `eval` subcommands to `app`. Bad input (a
// dataset file, a model file) throws an exception derived from std::invalid_argument (exit
// code 2 in main).
void RegisterHarCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_HAR_COMMAND_H_
