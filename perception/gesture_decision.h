// The decision between gesture models, from one window's (or trial's) distance to each model:
// which model, if any, the window is recognised as.
//
// Why not simply the nearest model under its own threshold (the rule before issue 17): models'
// distances are not on one scale. A model trained on varied performances (a broad covariance)
// is near to everything, a tight one far from everything, so a look-alike activity's window can
// be nearer, in raw distance, to the broad model than to its own. Each model's threshold is
// its own scale (a quantile of its training trials' cross-validated distances, gesture_model.h):
// the rule compares relative distances r = distance / threshold, so "r = 0.8" means "as typical
// of this model as most of its own held-out performances", whichever model it is.
//
// And when two models both accept a window with nearly the same relative distance, the window
// is ambiguous between look-alikes: a margin turns that into no decision (unrecognised, the
// operator repeats) rather than a coin toss between them.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "perception/gesture_model.h"

namespace conchrc::perception {

// Defaults, and valid values:
// - relative (true): compare r = distance / threshold; false: raw distances (the old rule).
//   On a first recording of the look-alike twin trials (walks and steps sideways, both ways;
//   docs/benchmarks.md, issue 17) relative distances took the mean TP rate from 0.752 to 0.829
//   (mean TN 0.975 -> 0.979); on the present ones both rules give the same answers.
// - margin (>= 0, default 0): the nearest accepting model (distance under its threshold) wins
//   only if every other model's compared value, accepting or not, is at least (1 + margin)
//   times its own; else no decision. 0: the nearest accepting model wins (ties: the first). Off by
//   default because it did not pay on the look-alike trials: 0.1 turned correct walks into no
//   decision (12/15 -> 10/15 on the sessions not looked at) and rejected no false positive; it is
//   there for model sets where it does.
struct GestureDecisionConfig {
  bool relative = true;
  double margin = 0.0;
};

struct GestureDecision {
  std::optional<std::size_t> model;      // the recognised model, none if none is decided
  std::optional<std::size_t> runner_up;  // the nearest model but the decided (or accepting) one
  bool ambiguous = false;  // the nearest accepts, but the runner-up is within the margin
};

// Throws std::invalid_argument if margin < 0 or not finite.
void ValidateDecisionConfig(const GestureDecisionConfig& config);

// Precondition (aborts otherwise): distances.size() == models.size(). Distances may be NaN or
// +inf (a window not yet full): such a model neither accepts nor competes.
GestureDecision DecideGesture(const std::vector<GestureModel>& models,
                              const std::vector<double>& distances,
                              const GestureDecisionConfig& config);

}  // namespace conchrc::perception
