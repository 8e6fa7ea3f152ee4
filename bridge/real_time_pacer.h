// serve-ros's pacing of simulated time against wall time (issue 14): simulated time runs at the
// real-time factor when the twin keeps up, and slower when it does not, never faster.
//
// When the twin falls behind (a camera frame rendered, a loaded machine) the pacer makes up at
// most max_catch_up of wall time and then paces from where the twin is, as a simulator with a
// real-time factor runs slower than it. Racing to make up a hold-up put it into a burst of
// simulated time on /clock: a client on simulated time (`conchrc bridge`) then saw the states
// still in flight as older than its watchdog age and stopped the robots, and the twin carried
// out commands as old as the burst. A real robot's time never jumps.
#ifndef CONCHRC_BRIDGE_REAL_TIME_PACER_H_
#define CONCHRC_BRIDGE_REAL_TIME_PACER_H_

namespace conchrc::bridge {

class RealTimePacer {
 public:
  // `factor`: simulated seconds per wall second, > 0; `max_catch_up`: wall seconds of a hold-up
  // made up by running faster, >= 0.
  explicit RealTimePacer(double factor, double max_catch_up = 0.01)
      : factor_(factor), max_catch_up_(max_catch_up) {}

  // `simulated` and `wall`: seconds since the start. Returns the wall seconds to sleep before
  // the next step (0: go on at once).
  double Wait(double simulated, double wall) {
    const double target = simulated / factor_ + behind_;
    if (target > wall) return target - wall;
    if (wall - target > max_catch_up_) behind_ += wall - target - max_catch_up_;
    return 0.0;
  }

  // [s] wall time the twin fell behind and did not make up.
  double behind() const { return behind_; }

 private:
  double factor_;
  double max_catch_up_;
  double behind_ = 0.0;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_REAL_TIME_PACER_H_
