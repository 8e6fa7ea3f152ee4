// Tells when a controller has stopped making progress towards its goal: the error (any
// non-negative measure the controller chooses, e.g. metres plus weighted radians) has not
// improved on the best value seen since the last Restart by 1 % (or by 1e-4, whichever is
// larger) for longer than the stall time. Used by the arm and base controllers inside the
// physics step: it never allocates and never throws.
#ifndef CONCHRC_CONTROL_STALL_DETECTOR_H_
#define CONCHRC_CONTROL_STALL_DETECTOR_H_

#include <algorithm>

namespace conchrc::control {

class StallDetector {
 public:
  // A new goal (or a disturbance after one was reached): the next Stalled call starts the clock
  // from its own time and error.
  void Restart() { fresh_ = true; }

  // `t` is simulated time [s], `error` the controller's current error, `stall_time` [s] > 0.
  // Returns true once the error has not improved for more than `stall_time`.
  bool Stalled(double t, double error, double stall_time) {
    if (fresh_) {
      fresh_ = false;
      best_error_ = error;
      last_progress_time_ = t;
    }
    if (error < best_error_ - std::max(0.01 * best_error_, 1e-4)) {
      best_error_ = error;
      last_progress_time_ = t;
    }
    return t - last_progress_time_ > stall_time;
  }

 private:
  bool fresh_ = false;
  double best_error_ = 0.0;
  double last_progress_time_ = 0.0;
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_STALL_DETECTOR_H_
