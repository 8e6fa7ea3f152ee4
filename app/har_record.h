// `conchrc har record --out DIR --trials N --seed S`: records twin trials of the simulated
// operator's gestures (pick_up, put_down) and of unrelated motions (idle, reach, walk), or with
// `--activities lookalike` the look-alike set (app/evaluation/lookalike_trials.h), in the public
// wrist-accelerometer dataset format (perception/accel_dataset.h), ready for `conchrc har train
// DIR` and `conchrc har eval`.
#ifndef CONCHRC_APP_HAR_RECORD_H_
#define CONCHRC_APP_HAR_RECORD_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

// Adds the `record` and `live` subcommands to the `har` command (`live`: the streaming
// classifier on a continuous twin session, see twin::RecordLiveSession). Bad input (the cell file,
// a count) throws an exception derived from std::invalid_argument (exit code 2 in main). The output
// folder must not exist yet, or be empty, so a recording is never mixed with an older one.
void RegisterHarRecordCommand(CLI::App* har);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_HAR_RECORD_H_
