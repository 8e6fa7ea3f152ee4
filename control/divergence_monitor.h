// Does the twin still mirror the cell? (issue 14) Per joint, the twin's prediction of where the
// joint will be one control period ahead (the controllers' servo reference at the end of the
// period: where the twin's own servo would take it) is compared with where it was measured a
// period later. An error above `bound` for `hold` s without a break is a divergence: one event
// when it starts (with the error) and one when the error is back under the bound. Between, the
// largest error is kept for the end event.
//
// Pure C++; does not allocate after construction (events go into a fixed ring; the oldest is
// dropped when the caller stops polling).
#ifndef CONCHRC_CONTROL_DIVERGENCE_MONITOR_H_
#define CONCHRC_CONTROL_DIVERGENCE_MONITOR_H_

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "control/ack_ring.h"

namespace conchrc::control {

struct DivergenceConfig {
  double bound = 0.05;  // rad (or m for prismatic joints), > 0
  double hold = 0.5;    // s above the bound before it counts, >= 0
};

struct DivergenceEvent {
  int joint = -1;       // index into the monitor's joints
  bool started = true;  // false: the error is back under the bound
  double time = 0.0;    // s
  double error = 0.0;   // |measured - predicted| now (started) or the largest (ended)
  double since = 0.0;   // s: when the error went over the bound
};

class DivergenceMonitor {
 public:
  // `joints`: names for the events' readers. Throws std::invalid_argument for a bound not
  // positive or a negative hold.
  DivergenceMonitor(std::vector<std::string> joints, DivergenceConfig config = {});

  // The twin's prediction for joint `joint` at the next period (a NaN forgets it).
  void Predict(int joint, double position);
  // Joint `joint` measured at `position` at time `t` (s): compared with its last prediction,
  // which is then used up.
  void Measure(int joint, double position, double t);
  // Forgets every prediction (after a pause: the first measurement after it is not compared).
  void Forget();

  std::optional<DivergenceEvent> Poll() { return events_.Pop(); }
  bool diverged(int joint) const { return joints_[static_cast<size_t>(joint)].reported; }
  // The last compared error of a joint (0 before the first comparison).
  double error(int joint) const { return joints_[static_cast<size_t>(joint)].error; }
  int diverged_count() const;
  long long comparisons() const { return comparisons_; }
  const std::string& name(int joint) const { return names_[static_cast<size_t>(joint)]; }
  int size() const { return static_cast<int>(names_.size()); }

 private:
  struct Joint {
    bool predicted = false;
    double prediction = 0.0;
    double error = 0.0;
    bool above = false;
    double since = 0.0;
    double largest = 0.0;
    bool reported = false;
  };
  std::vector<std::string> names_;
  std::vector<Joint> joints_;
  DivergenceConfig config_;
  long long comparisons_ = 0;
  AckRing<DivergenceEvent, 64> events_;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_DIVERGENCE_MONITOR_H_
