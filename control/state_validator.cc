#include "control/state_validator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace conchrc::control {

std::string_view ToString(StateRejection rejection) {
  switch (rejection) {
    case StateRejection::kNone:
      return "";
    case StateRejection::kWrongLength:
      return "wrong_length";
    case StateRejection::kUnknownJoint:
      return "unknown_joint";
    case StateRejection::kDuplicateJoint:
      return "duplicate_joint";
    case StateRejection::kNonFinite:
      return "non_finite";
    case StateRejection::kStale:
      return "stale";
  }
  return "?";
}

StateValidator::StateValidator(std::vector<std::string> known, std::vector<std::string> ignored,
                               double max_age)
    : known_(std::move(known)),
      ignored_(std::move(ignored)),
      max_age_(max_age),
      seen_(known_.size(), 0) {
  if (!(max_age_ > 0.0) || !std::isfinite(max_age_)) {
    throw std::invalid_argument("state validator: max_age must be positive and finite");
  }
  for (size_t i = 0; i < known_.size(); ++i) {
    if (!index_.emplace(known_[i], static_cast<int>(i)).second) {
      throw std::invalid_argument("state validator: joint '" + known_[i] + "' named twice");
    }
  }
  for (const std::string& name : ignored_) {
    if (!index_.emplace(name, kIgnored).second) {
      throw std::invalid_argument("state validator: joint '" + name + "' named twice");
    }
  }
  indices_.reserve(known_.size() + ignored_.size());
}

StateRejection StateValidator::Reject(StateRejection reason) {
  ++rejected_[static_cast<size_t>(reason)];
  count_ = 0;
  return reason;
}

long long StateValidator::rejected_total() const {
  long long total = 0;
  for (const long long n : rejected_) total += n;
  return total;
}

StateRejection StateValidator::Check(const JointStateView& message, double now) {
  const size_t n = message.names.size();
  if (message.positions.size() != n ||
      (!message.velocities.empty() && message.velocities.size() != n) ||
      (!message.efforts.empty() && message.efforts.size() != n)) {
    return Reject(StateRejection::kWrongLength);
  }
  auto finite = [](std::span<const double> values) {
    return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
  };
  if (!std::isfinite(message.stamp) || !finite(message.positions) || !finite(message.velocities) ||
      !finite(message.efforts)) {
    return Reject(StateRejection::kNonFinite);
  }
  if (!(std::abs(now - message.stamp) <= max_age_)) return Reject(StateRejection::kStale);
  if (indices_.size() < n) indices_.resize(n);  // grows once to the largest message
  std::fill(seen_.begin(), seen_.end(), 0);
  for (size_t i = 0; i < n; ++i) {
    const auto found = index_.find(message.names[i]);
    if (found == index_.end()) return Reject(StateRejection::kUnknownJoint);
    const int index = found->second;
    if (index >= 0) {
      if (seen_[static_cast<size_t>(index)]) return Reject(StateRejection::kDuplicateJoint);
      seen_[static_cast<size_t>(index)] = 1;
    }
    indices_[i] = index;
  }
  // (a repeated ignored name is harmless: nothing uses it)
  count_ = n;
  ++accepted_;
  return StateRejection::kNone;
}

}  // namespace conchrc::control
