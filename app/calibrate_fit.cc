#include "app/calibrate_fit.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace conchrc::app {
namespace {

// In ladder order within each row (the file comment of calibrate_fit.h): a speed, then its dwells.
const std::array<ParameterSpec, kCalibrationParameters> kSpecs = {{
    {"timing.baxter_speed", 0.5, 1.0, 1.0, TargetRow::kBaxterActions, -1},
    {"timing.youbot_speed", 0.5, 1.0, 1.0, TargetRow::kYoubotActions, -1},
    {"operator.pace", 0.7, 1.4, 1.0, TargetRow::kHumanActions, 1},
    {"timing.view_settle", 0.05, 2.0, 0.2, TargetRow::kBaxterActions, 0},
    {"timing.youbot_gripper_dwell", 0.0, 4.0, 0.0, TargetRow::kYoubotActions, 0},
    {"timing.base_settle", 0.0, 3.0, 0.0, TargetRow::kYoubotActions, 0},
}};

double Round3(double value) { return std::round(value * 1000.0) / 1000.0; }

std::string Text(double value) {
  std::string text = std::to_string(value);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

// More of a parameter, more time on its row: a pace or a dwell; a speed the other way.
bool AddsTimeUpwards(const ParameterSpec& spec) { return spec.exponent >= 0; }

// The parameter of `spec.row`'s ladder that moves when the row needs more (`more`) or less time:
// the first that can still add time, or the last that can still take it off; -1 if none.
int LadderStep(TargetRow row, bool more, const ParameterVector& value, const FitOptions& options) {
  int chosen = -1;
  for (int i = 0; i < kCalibrationParameters; ++i) {
    if (Spec(i).row != row || !options.fitted[i]) continue;
    const bool up = AddsTimeUpwards(Spec(i)) == more;  // the way this parameter must go
    const bool can = up ? value[i] < options.high[i] - 1e-9 : value[i] > options.low[i] + 1e-9;
    if (!can) continue;
    if (more) return i;
    chosen = i;
  }
  return chosen;
}

}  // namespace

const ParameterSpec& Spec(CalibrationParameter parameter) {
  return kSpecs[static_cast<std::size_t>(parameter)];
}
const ParameterSpec& Spec(int index) { return kSpecs[static_cast<std::size_t>(index)]; }

int ParameterIndex(std::string_view key) {
  for (int i = 0; i < kCalibrationParameters; ++i) {
    if (Spec(i).key == key) return i;
  }
  return -1;
}

ParameterVector DefaultParameters() {
  ParameterVector v{};
  for (int i = 0; i < kCalibrationParameters; ++i) v[i] = Spec(i).initial;
  return v;
}
ParameterVector LowerBounds() {
  ParameterVector v{};
  for (int i = 0; i < kCalibrationParameters; ++i) v[i] = Spec(i).low;
  return v;
}
ParameterVector UpperBounds() {
  ParameterVector v{};
  for (int i = 0; i < kCalibrationParameters; ++i) v[i] = Spec(i).high;
  return v;
}

std::array<bool, kTargetRows> LossRows(const ParameterMask& fitted) {
  std::array<bool, kTargetRows> rows{};
  for (int i = 0; i < kCalibrationParameters; ++i) {
    if (fitted[i]) rows[static_cast<int>(Spec(i).row)] = true;
  }
  rows[static_cast<int>(TargetRow::kCollaboration)] =
      rows[static_cast<int>(TargetRow::kYoubotActions)] ||
      rows[static_cast<int>(TargetRow::kHumanActions)];
  return rows;
}

double Loss(const CalibrationTarget& target, const Evaluation& evaluation,
            const ParameterMask& fitted) {
  if (evaluation.runs == 0 || evaluation.completed < evaluation.runs) {
    return std::numeric_limits<double>::infinity();
  }
  const std::array<bool, kTargetRows> counted = LossRows(fitted);
  double loss = 0.0;
  for (TargetRow row : kAllTargetRows) {
    const std::optional<RowTarget>& wanted = target.row(row);
    if (!wanted || !counted[static_cast<int>(row)]) continue;
    const double z = (evaluation.mean[static_cast<int>(row)] - wanted->mean) / wanted->Tolerance();
    loss += z * z;
  }
  return loss;
}

ParameterVector NextCandidate(const CalibrationTarget& target,
                              const std::vector<Evaluation>& history, const FitOptions& options) {
  if (history.empty()) throw std::invalid_argument("NextCandidate: no evaluation yet");
  const Evaluation& last = history.back();
  ParameterVector next = last.parameters;
  if (last.completed < last.runs) {
    // A candidate with a run that did not complete is no fit, and its rows (of the runs that
    // did, or of a stalled timeline) are no guide: halve the way back to the best candidate
    // whose runs all completed (a backtracking step), if there is one.
    const Evaluation* best = nullptr;
    for (const Evaluation& e : history) {
      if (e.runs > 0 && e.completed == e.runs && (best == nullptr || e.loss < best->loss)) {
        best = &e;
      }
    }
    if (best != nullptr) {
      for (int i = 0; i < kCalibrationParameters; ++i) {
        next[i] = Round3(0.5 * (last.parameters[i] + best->parameters[i]));
      }
      return next;
    }
  }
  for (TargetRow row : kAllTargetRows) {
    const std::optional<RowTarget>& wanted = target.row(row);
    if (!wanted) continue;
    const int r = static_cast<int>(row);
    const double t1 = last.mean[r];
    if (!(t1 > 0.0)) continue;  // no time measured: nothing to scale
    const int i = LadderStep(row, wanted->mean > t1, last.parameters, options);
    if (i < 0) continue;  // every parameter of the row is at its bound (or not fitted)
    const ParameterSpec& spec = Spec(i);
    const bool dwell = spec.exponent == 0;
    const auto x_of = [&](double value) { return dwell ? value : std::pow(value, spec.exponent); };
    const double x1 = x_of(last.parameters[i]);
    // the latest earlier evaluation whose runs completed at another value of this parameter,
    // the row's other parameters as in the last one
    const Evaluation* other = nullptr;
    for (auto it = history.rbegin() + 1; it != history.rend(); ++it) {
      if (it->completed < it->runs || !(it->mean[r] > 0.0)) continue;
      bool same_others = true;
      for (int j = 0; j < kCalibrationParameters; ++j) {
        if (j != i && Spec(j).row == row &&
            std::abs(it->parameters[j] - last.parameters[j]) > 1e-9) {
          same_others = false;
        }
      }
      if (same_others && std::abs(it->parameters[i] - last.parameters[i]) > 1e-9) {
        other = &*it;
        break;
      }
    }
    double x = 0.0;
    bool stepped = false;
    if (other != nullptr) {
      const double x2 = x_of(other->parameters[i]);
      const double slope = (t1 - other->mean[r]) / (x1 - x2);
      // a secant with the physical sign (more x, more time) and, for a speed or a pace, not
      // flatter than a tenth of the proportional model's; otherwise the first step's rule
      const double flattest = dwell ? 0.0 : 0.1 * t1 / x1;
      if (std::isfinite(slope) && slope > flattest) {
        x = x1 + (wanted->mean - t1) / slope;
        stepped = true;
      }
    }
    double value = 0.0;
    if (stepped) {
      value = dwell ? x : (x > 0.0 && std::isfinite(x) ? std::pow(x, 1.0 / spec.exponent) : -1.0);
      if (!dwell && !(value > 0.0)) continue;
    } else if (dwell) {
      // halfway to the bound the row's need points at
      const double bound = wanted->mean > t1 ? options.high[i] : options.low[i];
      value = 0.5 * (last.parameters[i] + bound);
    } else {
      // proportional: the whole row time scales with x
      x = x1 * wanted->mean / t1;
      if (!(x > 0.0) || !std::isfinite(x)) continue;
      value = std::pow(x, 1.0 / spec.exponent);
    }
    next[i] = Round3(std::clamp(value, options.low[i], options.high[i]));
  }
  // A step back onto a candidate that stalled goes halfway there instead (bisecting towards
  // where the twin stops completing).
  for (bool moved = true; moved;) {
    moved = false;
    for (const Evaluation& e : history) {
      if (e.completed < e.runs && e.parameters == next && next != last.parameters) {
        for (int i = 0; i < kCalibrationParameters; ++i) {
          next[i] = Round3(0.5 * (next[i] + last.parameters[i]));
        }
        moved = true;
      }
    }
  }
  return next;
}

void CheckFitOptions(const FitOptions& options) {
  if (options.max_evaluations < 1) {
    throw std::invalid_argument("calibrate: --evaluations must be at least 1");
  }
  for (int i = 0; i < kCalibrationParameters; ++i) {
    const ParameterSpec& spec = Spec(i);
    const std::string key(spec.key);
    if (!(options.low[i] >= spec.low && options.high[i] <= spec.high &&
          options.low[i] <= options.high[i])) {
      throw std::invalid_argument("calibrate: the bounds of " + key + " (" + Text(options.low[i]) +
                                  " .. " + Text(options.high[i]) + ") must lie within " +
                                  Text(spec.low) + " .. " + Text(spec.high) +
                                  ", low <= high (docs/calibration.md says why)");
    }
    if (!(options.start[i] >= options.low[i] && options.start[i] <= options.high[i])) {
      throw std::invalid_argument("calibrate: the start value of " + key + " (" +
                                  Text(options.start[i]) + ") must be in [" + Text(options.low[i]) +
                                  ", " + Text(options.high[i]) + "]");
    }
  }
}

FitResult Fit(const CalibrationTarget& target, const Evaluator& evaluate, const FitOptions& options,
              const std::function<void(const Evaluation&, int index)>& progress) {
  CheckFitOptions(options);
  FitResult result;
  result.options = options;
  ParameterVector candidate = options.start;
  for (int k = 0; k < options.max_evaluations; ++k) {
    Evaluation evaluation = evaluate(candidate);
    evaluation.parameters = candidate;
    evaluation.loss = Loss(target, evaluation, options.fitted);
    result.evaluations.push_back(evaluation);
    if (evaluation.loss < result.evaluations[result.best].loss) result.best = k;
    if (progress) progress(evaluation, k);
    const ParameterVector next = NextCandidate(target, result.evaluations, options);
    const bool seen = std::any_of(result.evaluations.begin(), result.evaluations.end(),
                                  [&](const Evaluation& e) { return e.parameters == next; });
    if (seen) {
      result.converged = true;
      break;
    }
    candidate = next;
  }
  return result;
}

}  // namespace conchrc::app
