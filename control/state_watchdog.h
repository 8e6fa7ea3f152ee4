// The watchdog between the real robots' measured states and everything that commands them
// (issue 14, Safety).
//
// Each source (a robot's joint states, the base odometry, ...) reports the stamp of its newest
// accepted state (s, the cycle's clock). At each cycle the watchdog compares them with the time
// now: a source with no state yet, or whose newest is older than max_age (default 0.1 s), trips
// it. While tripped every robot is commanded to stand still (zero velocity) and the planners
// pause. It does not reset by itself: once every source is fresh again the operator must
// confirm (Confirm, from a topic or service) before commands and plans resume; a confirmation
// while some source is still stale is refused (and counted), not remembered.
//
// At start (no state ever received) it waits without needing a confirmation: the first time
// every source is fresh it runs (start_needs_confirmation = false, the default).
// Pure C++; does not allocate after construction.
#ifndef CONCHRC_CONTROL_STATE_WATCHDOG_H_
#define CONCHRC_CONTROL_STATE_WATCHDOG_H_

#include <string>
#include <string_view>
#include <vector>

namespace conchrc::control {

enum class WatchdogState {
  kWaiting,          // no state from every source yet (start): stand still
  kRunning,          // every source fresh, confirmed: commands go out, planners plan
  kTripped,          // a source went stale: stand still, planners paused
  kAwaitingConfirm,  // fresh again after a trip: still standing still until Confirm
};
std::string_view ToString(WatchdogState state);

struct WatchdogConfig {
  double max_age = 0.1;  // s, > 0
  bool start_needs_confirmation = false;
};

class StateWatchdog {
 public:
  // `sources`: names for messages, at least one. Throws std::invalid_argument for max_age not
  // positive and finite, or no source.
  StateWatchdog(std::vector<std::string> sources, WatchdogConfig config = {});

  // The newest accepted state of source `index` has stamp `stamp` (s). Older stamps than the
  // one held are ignored.
  void Stamp(int index, double stamp);
  // The state at time `now` (s). Returns the new state.
  WatchdogState Update(double now);
  // The operator's confirmation: true when it resumed the robots (every source fresh at the
  // last Update and awaiting confirmation, or waiting with start_needs_confirmation).
  bool Confirm();

  WatchdogState state() const { return state_; }
  // Commands may be sent and plans made.
  bool running() const { return state_ == WatchdogState::kRunning; }
  int trips() const { return trips_; }
  int refused_confirmations() const { return refused_; }
  // The first stale source at the last Update (-1 if none), and its age (s; +inf if never).
  int stale_source() const { return stale_; }
  double stale_age() const { return stale_age_; }
  const std::string& source_name(int index) const { return names_[static_cast<size_t>(index)]; }
  double max_age() const { return config_.max_age; }

 private:
  std::vector<std::string> names_;
  std::vector<double> stamps_;
  std::vector<bool> seen_;
  WatchdogConfig config_;
  WatchdogState state_ = WatchdogState::kWaiting;
  int trips_ = 0;
  int refused_ = 0;
  int stale_ = 0;
  double stale_age_ = 0.0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_STATE_WATCHDOG_H_
