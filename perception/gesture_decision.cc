#include "perception/gesture_decision.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "perception/invariant.h"

namespace conchrc::perception {

void ValidateDecisionConfig(const GestureDecisionConfig& config) {
  if (!(config.margin >= 0.0) || !std::isfinite(config.margin)) {
    throw std::invalid_argument("gesture decision: margin must be a finite number >= 0");
  }
}

GestureDecision DecideGesture(const std::vector<GestureModel>& models,
                              const std::vector<double>& distances,
                              const GestureDecisionConfig& config) {
  internal::Demand(distances.size() == models.size(), "one distance per gesture model");
  const auto value = [&](std::size_t i) {
    return config.relative ? distances[i] / models[i].threshold() : distances[i];
  };
  // the nearest accepting model (under its own threshold), and the nearest of all the others
  // (accepting or not: a window almost as near to a model that rejects it is not clear-cut)
  std::optional<std::size_t> first, second;
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (distances[i] < models[i].threshold() && (!first || value(i) < value(*first))) first = i;
  }
  for (std::size_t i = 0; i < models.size(); ++i) {
    if (first && i == *first) continue;
    // NaN or +inf (a window not yet full) never competes
    if (!(value(i) < std::numeric_limits<double>::infinity())) continue;
    if (!second || value(i) < value(*second)) second = i;
  }
  GestureDecision out;
  out.runner_up = second;
  if (!first) return out;
  // margin 0 is exactly the nearest accepting model (the rule before issue 17 when raw)
  if (config.margin > 0.0 && second && !(value(*second) >= (1.0 + config.margin) * value(*first))) {
    out.ambiguous = true;
    return out;
  }
  out.model = first;
  return out;
}

}  // namespace conchrc::perception
