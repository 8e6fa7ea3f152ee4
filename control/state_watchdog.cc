#include "control/state_watchdog.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace conchrc::control {

std::string_view ToString(WatchdogState state) {
  switch (state) {
    case WatchdogState::kWaiting:
      return "waiting";
    case WatchdogState::kRunning:
      return "running";
    case WatchdogState::kTripped:
      return "tripped";
    case WatchdogState::kAwaitingConfirm:
      return "awaiting_confirmation";
  }
  return "?";
}

StateWatchdog::StateWatchdog(std::vector<std::string> sources, WatchdogConfig config)
    : names_(std::move(sources)),
      stamps_(names_.size(), 0.0),
      seen_(names_.size(), false),
      config_(config) {
  if (names_.empty()) throw std::invalid_argument("watchdog: at least one state source needed");
  if (!(config_.max_age > 0.0) || !std::isfinite(config_.max_age)) {
    throw std::invalid_argument("watchdog: max_age must be positive and finite, got " +
                                std::to_string(config_.max_age));
  }
}

void StateWatchdog::Stamp(int index, double stamp) {
  const auto i = static_cast<size_t>(index);
  if (i >= stamps_.size() || !std::isfinite(stamp)) return;
  if (seen_[i] && stamp <= stamps_[i]) return;
  stamps_[i] = stamp;
  seen_[i] = true;
}

WatchdogState StateWatchdog::Update(double now) {
  stale_ = -1;
  stale_age_ = 0.0;
  for (size_t i = 0; i < stamps_.size(); ++i) {
    const double age = seen_[i] ? now - stamps_[i] : std::numeric_limits<double>::infinity();
    // (a NaN clock is stale too)
    if (!(age <= config_.max_age)) {
      stale_ = static_cast<int>(i);
      stale_age_ = age;
      break;
    }
  }
  const bool fresh = stale_ < 0;
  switch (state_) {
    case WatchdogState::kWaiting:
      if (fresh && !config_.start_needs_confirmation) state_ = WatchdogState::kRunning;
      break;
    case WatchdogState::kRunning:
      if (!fresh) {
        state_ = WatchdogState::kTripped;
        ++trips_;
      }
      break;
    case WatchdogState::kTripped:
      if (fresh) state_ = WatchdogState::kAwaitingConfirm;
      break;
    case WatchdogState::kAwaitingConfirm:
      if (!fresh) state_ = WatchdogState::kTripped;
      break;
  }
  return state_;
}

bool StateWatchdog::Confirm() {
  const bool fresh = stale_ < 0;
  const bool waiting_for_it =
      state_ == WatchdogState::kAwaitingConfirm ||
      (state_ == WatchdogState::kWaiting && config_.start_needs_confirmation);
  if (waiting_for_it && fresh) {
    state_ = WatchdogState::kRunning;
    return true;
  }
  if (state_ != WatchdogState::kRunning) ++refused_;
  return false;
}

}  // namespace conchrc::control
