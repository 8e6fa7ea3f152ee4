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
#ifndef CONCHRC_APP_EVALUATION_OPERATOR_TRIALS_H_
#define CONCHRC_APP_EVALUATION_OPERATOR_TRIALS_H_

#include <cstdint>
#include <vector>

#include "perception/accel_dataset.h"
#include "perception/har_evaluation.h"
#include "twin/cell.h"
#include "twin/imu_sampler.h"
#include "twin/operator_model.h"

namespace conchrc::app {

// Defaults and valid values: trial counts >= 0 (model_trials 0: no _MODEL folders);
// sessions >= 1; lead_s, tail_s >= 0.
//
// Sessions: each session is a fresh twin (the operator starting from rest) with its own seed
// (seed, seed + 1, ...), so its own operator draws and its own watch (a new constant bias per
// axis, as a watch strapped on again or another watch). Models trained on one session learn that
// session's bias as if it were part of the gesture and miss gestures of another session; train
// on several. The counts are per session.
//
// Before each gesture the arm is either where the last performance left it (the ready pose) or,
// with probability 1/2, first lowered to hanging (as after putting an object down in the
// scenario), so that trials include the arm's move to the ready pose shortly before the stroke.
struct OperatorTrialsConfig {
  int model_trials = 12;  // per gesture and session, for <gesture>_MODEL
  int test_trials = 6;    // per gesture and per unrelated activity and session, held out
  int sessions = 1;
  double lead_s = 0.15;
  double tail_s = 0.25;
  std::uint64_t seed = 1;  // session i: operator variability seed + i; IMU noise imu.seed ^ that
  twin::OperatorModelConfig operator_config;  // sloppy_gesture_probability is forced to 0: trials
                                              // are of gestures as the operator means them
  twin::ImuSamplerConfig imu;
};

// Activities in order: idle, pick_up, put_down, reach, walk (the dataset reader sorts them by
// name too), each holding the sessions' trials one session after the other. pick_up and put_down
// have model and test trials; the others test trials only. Throws std::invalid_argument for invalid
// counts; aborts if the twin raises a MuJoCo warning.
std::vector<perception::ActivityTrials> RecordOperatorTrials(const twin::Cell& cell,
                                                             const OperatorTrialsConfig& config);

// Writes a recording in the dataset format: <root>/<activity>_MODEL/model_NNN.txt and
// <root>/<activity>/test_NNN.txt. Throws perception::AccelDatasetError if a file cannot be
// written.
void WriteOperatorTrials(const std::vector<perception::ActivityTrials>& trials,
                         const std::string& root);

// A continuous session for measuring HAR on the live stream, as the scenario feeds it: the watch
// samples every physics step's sensors for the whole session (no cutting), while the operator
// goes through rounds like the scenario's operator actions, each from where the last one left
// the body: stand a while; the pick_up gesture (from the hanging arm); walk sideways along the
// table (0.5 .. 1 m, like walking to the youBot), reach to the table, retract, walk back; reach
// to the table (like putting an object down), retract; the put_down gesture; every third round
// a final check (turning to look around), every other round a reach and a walk with the arm in
// the gesture's ready pose (forearm forward) as a gesture leaves it. Every behaviour except the
// first idle starts after a drawn reaction time, as in the scenario.
// Defaults and valid values: rounds >= 1 (each has one pick_up and one put_down).
struct LiveSessionConfig {
  int rounds = 10;
  std::uint64_t seed = 1;  // operator variability; the IMU noise uses imu.seed ^ seed
  twin::OperatorModelConfig operator_config;  // as given (sloppy_gesture_probability included)
  twin::ImuSamplerConfig imu;
};

struct LiveSession {
  std::vector<perception::ImuSample> samples;  // the whole stream, at the watch's rate
  // What the operator did, in time order, not overlapping: "pick_up" / "put_down" for a
  // gesture's stroke and return (gesture_start .. gesture_end), "ready" for the arm's move to the
  // ready pose before it, "wait" for reaction times, and the behaviour's name (walk, reach,
  // retract, idle, final_check) for the others.
  std::vector<perception::StreamLabel> labels;
  int sloppy_gestures = 0;  // gestures performed too small to be recognised
};

// Throws std::invalid_argument for rounds < 1; aborts if the twin raises a MuJoCo warning or a
// behaviour is rejected.
LiveSession RecordLiveSession(const twin::Cell& cell, const LiveSessionConfig& config);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_EVALUATION_OPERATOR_TRIALS_H_
