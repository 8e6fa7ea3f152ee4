// The outputs of `conchrc calibrate`: the calibrated scenario file, the report of fitted against
// target row by row, and the record of every evaluation.
#ifndef CONCHRC_APP_CALIBRATE_REPORT_H_
#define CONCHRC_APP_CALIBRATE_REPORT_H_

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/calibrate_fit.h"
#include "app/calibrate_target.h"
#include "app/scenario/scenario_config.h"

namespace conchrc::app {

// `config` with the fitted `parameters` set (every parameter of calibrate_fit.h, by its key).
ScenarioConfig WithParameters(ScenarioConfig config, const ParameterVector& parameters);
// The parameters `config` holds, in the fit's order.
ParameterVector ParametersOf(const ScenarioConfig& config);

// A scenario file holding every key of `config` (LoadScenarioConfig reads it back to the same
// configuration), its paths relative to the folder of `file`, after the comment lines `header`
// (each line gets "# ").
std::string ScenarioYaml(const ScenarioConfig& config, const std::filesystem::path& file,
                         const std::vector<std::string>& header);

// Markdown: the target, each parameter (bounds, start, fitted), the rows (target mean and sd,
// tolerance, twin mean and sd, difference, within the tolerance or not) and every evaluation.
std::string CalibrationReport(const CalibrationTarget& target, const FitResult& fit,
                              const std::string& command);

// Everything above as JSON (format conchrc-calibration/1).
nlohmann::json CalibrationJson(const CalibrationTarget& target, const FitResult& fit,
                               const std::string& command);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CALIBRATE_REPORT_H_
