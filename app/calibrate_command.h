// `conchrc calibrate TARGET`: fits the twin's timing parameters (app/calibrate_fit.h) to a
// target of Table I rows (app/calibrate_target.h) and writes, into --out DIR:
// - scenario.yaml (or --write-scenario FILE): the scenario with the fitted parameters;
// - report.md: fitted against target row by row, the parameters, every evaluation;
// - calibration.json: the same as data;
// - eval-<k>/ and eval-<k>.log: each candidate's run folder (`conchrc run --runs N --seed S
//   --jobs J`, a child process of this executable: the batch machinery of `run`, seeds in
//   parallel processes) and its output.
// Progress goes to standard error. Bad input (the target, the scenario, a --set, a run folder
// of another cell) is exit 2 before any run starts.
#ifndef CONCHRC_APP_CALIBRATE_COMMAND_H_
#define CONCHRC_APP_CALIBRATE_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

void RegisterCalibrateCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CALIBRATE_COMMAND_H_
