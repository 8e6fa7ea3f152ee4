// The fit of `conchrc calibrate`: the twin's timing parameters, their bounds, the loss, and the
// optimiser.
//
// Parameters (scenario keys; docs/calibration.md says why each and its bounds), each driving one
// row of Table I:
// - timing.baxter_speed in [0.5, 1]: the fraction of the paper's 0.6 rad/s joint limit Baxter's
//   arms cruise at (x the controllers' 0.95 margin). Never above 1: the paper's limits are the
//   real robots' (Section V), and the twin's controllers keep them as hard limits anyway.
//   Baxter actions (time ~ a + b / speed).
// - timing.youbot_speed in [0.5, 1]: the same for the youBot's arm (0.6 rad/s) and base
//   (0.4 m/s, 0.3 rad/s). youBot actions.
// - operator.pace in [0.7, 1.4]: the median of the operator's per-run pace factor, which
//   multiplies every motion duration of the operator (docs/operator.md); the bounds are the
//   range the per-run factor is already clamped to, a brisk to a slow adult. Human actions
//   (time ~ a + b x pace); reaction times, the gestures' strokes (what the HAR models were
//   trained on), the recogniser's latency, the inspection by hand and the final check do not
//   scale with it.
// - timing.view_settle in [0.05, 2] s: the arm still before each inspection view (the image
//   taken and read while it holds). Baxter actions (time ~ a + b x dwell).
// - timing.youbot_gripper_dwell in [0, 4] s: the youBot's fingers held after a close on an
//   object or the hand-over's open. youBot actions.
// - timing.base_settle in [0, 3] s: the youBot's base held at its goal after a move. youBot
//   actions.
// Each row depends mostly on its own parameters (the robots' action rows exclude their waits for
// each other and for the operator), so the optimiser is coordinate-wise, one parameter per row
// and step: the row's parameters form a ladder in the order above (a speed, then its dwells).
// A row that needs more time moves the first of them that can still add time (a speed above
// its lower bound, a dwell below its upper one); a row that needs less, the last that can still
// take time off. So a dwell moves only once the speed is pinned at its bound, and comes back
// to its bound before the speed moves again. The step: a secant on the row in the parameter's
// natural variable (1 / speed, pace, dwell) through the last evaluation and the latest earlier
// completed one at another value of it with the row's other parameters equal; without one, a
// proportional step (the whole row time scales with 1 / speed or with the pace) or, for a
// dwell, halfway to the bound it moves towards. Steps are clamped to the bounds and rounded to
// 0.001. A candidate one of whose runs did not complete (a stall: the twin's arms fail some
// approaches at some timelines) is no guide: it is followed by the midpoint between it and the
// best candidate that completed (backtracking), the secants leave it out, and a step back onto
// it goes halfway there instead (bisecting towards where the twin stops completing). It stops
// when the next candidate was evaluated already, or after max_evaluations. Every candidate runs
// the same seeds (common random numbers), so a fit is deterministic for its seeds and the loss
// compares like with like. Parameters can be left out of the fit (held at their start) and
// their bounds narrowed (FitOptions), e.g. a speed kept where the cell is known to work.
//
// Loss: sum over the target's rows that the fit moves (LossRows) of ((twin mean - target mean) /
// tolerance)^2, the tolerance max(target sd, 10 % of the target mean) (the goal's band: a loss
// below 1 per row is within it); a candidate with a run that did not complete gets the loss
// +infinity.
#ifndef CONCHRC_APP_CALIBRATE_FIT_H_
#define CONCHRC_APP_CALIBRATE_FIT_H_

#include <array>
#include <functional>
#include <string_view>
#include <vector>

#include "app/calibrate_target.h"

namespace conchrc::app {

enum class CalibrationParameter {
  kBaxterSpeed = 0,
  kYoubotSpeed,
  kOperatorPace,
  kViewSettle,
  kYoubotGripperDwell,
  kBaseSettle
};
inline constexpr int kCalibrationParameters = 6;
using ParameterVector = std::array<double, kCalibrationParameters>;
using ParameterMask = std::array<bool, kCalibrationParameters>;

struct ParameterSpec {
  std::string_view key;  // the scenario key, e.g. "timing.baxter_speed"
  double low = 0.0;      // the physical bounds (docs/calibration.md says why)
  double high = 0.0;
  double initial = 1.0;  // the uncalibrated default
  TargetRow row;         // the row it drives
  // The row's time is modelled as a + b * x with x = value^exponent: -1 a speed, +1 a pace
  // (both scale the whole row: a proportional first step), 0 a dwell (x = value, added to a
  // part of the row: its first step goes halfway to the bound).
  int exponent = 1;
};

const ParameterSpec& Spec(CalibrationParameter parameter);
const ParameterSpec& Spec(int index);
// The index of the parameter with scenario key `key`, or -1.
int ParameterIndex(std::string_view key);
// The specs' defaults and bounds as vectors.
ParameterVector DefaultParameters();
ParameterVector LowerBounds();
ParameterVector UpperBounds();

// One candidate, evaluated: the twin's row means and sds over the candidate's runs.
struct Evaluation {
  ParameterVector parameters{};
  std::array<double, kTargetRows> mean{};
  std::array<double, kTargetRows> sd{};
  int runs = 0;
  int completed = 0;
  double loss = 0.0;  // set by Fit (Loss)
};

// The rows the loss counts: those a fitted parameter drives, and the collaboration (youBot plus
// human actions) when one of its rows is. A row no fitted parameter moves is left out: its
// differences between candidates are the seeds' timelines, not the fit's doing, and would
// choose the best candidate by noise (the paper's human row, out of reach, did: 2026-12-18).
std::array<bool, kTargetRows> LossRows(const ParameterMask& fitted);
double Loss(const CalibrationTarget& target, const Evaluation& evaluation,
            const ParameterMask& fitted = {true, true, true, true, true, true});

// Runs the twin at `parameters` (the candidate's runs, all with the same seeds) and fills
// mean, sd, runs and completed.
using Evaluator = std::function<Evaluation(const ParameterVector& parameters)>;

struct FitOptions {
  int max_evaluations = 8;  // >= 1
  ParameterVector start = DefaultParameters();
  // The parameters the fit moves; the others stay at their start.
  ParameterMask fitted = {true, true, true, true, true, true};
  // Bounds of the fit, within the specs' (a narrower range: e.g. a speed where the cell works).
  ParameterVector low = LowerBounds();
  ParameterVector high = UpperBounds();
};

struct FitResult {
  std::vector<Evaluation> evaluations;  // in the order run
  std::size_t best = 0;                 // index of the lowest loss (the first of equals)
  bool converged = false;               // stopped because no parameter moved
  FitOptions options;                   // as given: which parameters moved, in which bounds
};

// The next candidate from the evaluations so far (see the file comment). Parameters not fitted
// or whose row the target lacks stay at their value in the last evaluation.
ParameterVector NextCandidate(const CalibrationTarget& target,
                              const std::vector<Evaluation>& history,
                              const FitOptions& options = {});

// Throws std::invalid_argument naming the key for bounds outside the spec's or inverted, or a
// start outside the bounds, and for max_evaluations < 1.
void CheckFitOptions(const FitOptions& options);
FitResult Fit(const CalibrationTarget& target, const Evaluator& evaluate, const FitOptions& options,
              const std::function<void(const Evaluation&, int index)>& progress = {});

}  // namespace conchrc::app

#endif  // CONCHRC_APP_CALIBRATE_FIT_H_
