// `conchrc perception eval-visual` and `conchrc perception eval-tags`: Product Defect Detection
// measured on the twin's own renders (app/evaluation/inspection_evaluation.h): objects with rendered
// surface defects (or QR tags) presented before the inspection camera at varied poses, judged by
// the DefectInspector; prints the confusion matrix, the accuracy and the latency per view.
#ifndef CONCHRC_APP_PERCEPTION_COMMAND_H_
#define CONCHRC_APP_PERCEPTION_COMMAND_H_

#include <CLI/CLI.hpp>

namespace conchrc::app {

// Adds the `perception` subcommand and its `eval-visual` and `eval-tags` subcommands. Bad input
// throws an exception derived from std::invalid_argument (exit code 2 in main).
void RegisterPerceptionCommand(CLI::App& app);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_PERCEPTION_COMMAND_H_
