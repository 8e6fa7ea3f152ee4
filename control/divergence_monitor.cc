#include "control/divergence_monitor.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace conchrc::control {

DivergenceMonitor::DivergenceMonitor(std::vector<std::string> joints, DivergenceConfig config)
    : names_(std::move(joints)), joints_(names_.size()), config_(config) {
  if (!(config_.bound > 0.0) || !std::isfinite(config_.bound)) {
    throw std::invalid_argument("divergence monitor: bound must be positive and finite");
  }
  if (!(config_.hold >= 0.0) || !std::isfinite(config_.hold)) {
    throw std::invalid_argument("divergence monitor: hold must be >= 0 and finite");
  }
}

void DivergenceMonitor::Predict(int joint, double position) {
  Joint& j = joints_[static_cast<size_t>(joint)];
  j.predicted = std::isfinite(position);
  j.prediction = position;
}

void DivergenceMonitor::Forget() {
  for (Joint& j : joints_) j.predicted = false;
}

void DivergenceMonitor::Measure(int joint, double position, double t) {
  Joint& j = joints_[static_cast<size_t>(joint)];
  if (!j.predicted) return;
  j.predicted = false;
  ++comparisons_;
  // (a NaN measurement never reaches here: the state validator rejects it; if it did, it
  // counts as diverged)
  const double error = std::abs(position - j.prediction);
  j.error = std::isfinite(error) ? error : std::numeric_limits<double>::infinity();
  if (!(j.error <= config_.bound)) {
    if (!j.above) {
      j.above = true;
      j.since = t;
      j.largest = 0.0;
    }
    j.largest = std::max(j.largest, j.error);
    if (!j.reported && t - j.since >= config_.hold) {
      j.reported = true;
      events_.Push({joint, true, t, j.error, j.since});
    }
    return;
  }
  if (j.reported) events_.Push({joint, false, t, j.largest, j.since});
  j.above = false;
  j.reported = false;
}

int DivergenceMonitor::diverged_count() const {
  return static_cast<int>(
      std::count_if(joints_.begin(), joints_.end(), [](const Joint& j) { return j.reported; }));
}

}  // namespace conchrc::control
