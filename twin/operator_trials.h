// Twin trials for Human Activity Recognition: the simulated operator performs the scenario's
// gestures (`pick_up`, `put_down`) and unrelated motions (reaching, walking, idling) in the cell,
// with natural variability, while the simulated smartwatch (twin/imu_sampler.h) records; each
// performance is cut into one trial, as the public wrist-accelerometer dataset holds them
// (perception/accel_dataset.h), so `conchrc har train` / `har eval` and the tests train and
// measure on the twin's own operator.
//
// One continuous session in one physics loop: the operator idles a drawn time between
// performances and starts each from where the previous one left the body. A gesture trial runs
// from a drawn lead (0 .. lead_s) before the stroke starts to tail_s after the arm is back;
// unrelated trials span the whole behaviour (reaction time excluded).
#ifndef CONCHRC_TWIN_OPERATOR_TRIALS_H_
#define CONCHRC_TWIN_OPERATOR_TRIALS_H_

#include <cstdint>
#include <vector>

#include "perception/accel_dataset.h"
#include "twin/cell.h"
#include "twin/imu_sampler.h"
#include "twin/operator_model.h"

namespace conchrc::twin {

// Defaults and valid values: trial counts >= 0 (model_trials 0: no _MODEL folders);
// lead_s, tail_s >= 0.
struct OperatorTrialsConfig {
  int model_trials = 12;  // per gesture, for <gesture>_MODEL
  int test_trials = 6;    // per gesture and per unrelated activity, held out
  double lead_s = 0.15;
  double tail_s = 0.25;
  std::uint64_t seed = 1;               // operator variability; the IMU noise uses imu.seed ^ seed
  OperatorModelConfig operator_config;  // sloppy_gesture_probability is forced to 0: trials
                                        // are of gestures as the operator means them
  ImuSamplerConfig imu;
};

// Activities in order: idle, pick_up, put_down, reach, walk (the dataset reader sorts them by
// name too). pick_up and put_down have model and test trials; the others test trials only.
// Throws std::invalid_argument for invalid counts; aborts if the twin raises a MuJoCo warning.
std::vector<perception::ActivityTrials> RecordOperatorTrials(const Cell& cell,
                                                             const OperatorTrialsConfig& config);

// Writes a recording in the dataset format: <root>/<activity>_MODEL/model_NNN.txt and
// <root>/<activity>/test_NNN.txt. Throws perception::AccelDatasetError if a file cannot be
// written.
void WriteOperatorTrials(const std::vector<perception::ActivityTrials>& trials,
                         const std::string& root);

}  // namespace conchrc::twin

#endif  // CONCHRC_TWIN_OPERATOR_TRIALS_H_
