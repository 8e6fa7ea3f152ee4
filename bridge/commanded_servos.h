// The twin's joints driven by commands from outside (serve-ros: the robots' ROS topics), as a
// controller of the physics loop (control/controller.h) over the cell's position servos.
//
// Each joint holds at most one command: a velocity [rad/s or m/s] or a position target [rad or
// m] approached at a speed. Every control tick the joint's reference velocity is
//   velocity command, clamped to +-max_velocity, while it is fresher than command_timeout,
//   (target - reference) / dt clamped to +-speed (and +-max_velocity) for a position target,
//   0 otherwise (no command, a stale velocity command: the joint stops and holds),
// then cut so that the reference stays inside the joint range. The reference is integrated by
// control::ServoGroup (velocity feed-forward, the twin's own arm and base servos' law), so a
// velocity command moves the joint at that velocity, as Baxter's velocity mode does.
//
// Times are simulated seconds (the loop's data->time). Command setters are called between
// physics steps by the thread that owns the loop (they do not allocate); Update never throws,
// never allocates and never reads the wall clock.
#ifndef CONCHRC_BRIDGE_COMMANDED_SERVOS_H_
#define CONCHRC_BRIDGE_COMMANDED_SERVOS_H_

#include <mujoco/mujoco.h>

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "control/controller.h"
#include "control/servo_group.h"

namespace conchrc::bridge {

class CommandedServos : public control::Controller {
 public:
  // `actuators`: position-servo names (at most control::kMaxGroupJoints), `max_velocity` per
  // joint (> 0, same length), `command_timeout` > 0 [s].
  CommandedServos(std::string name, std::vector<std::string> actuators,
                  std::vector<double> max_velocity, double command_timeout);

  std::string_view name() const override { return name_; }
  std::span<const std::string> claimed_actuators() const override { return actuators_; }
  void Start(const mjModel& model, const mjData& data) override;
  control::UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) override;
  void Substep(const mjModel& /*model*/, mjData* data) override { group_.Advance(data); }

  int size() const { return static_cast<int>(actuators_.size()); }
  // Index of the joint of actuator `actuator_name`, or -1.
  int IndexOf(std::string_view actuator_name) const;

  // Commands for joint i (0 <= i < size()), received at simulated time `now`. Non-finite values
  // are refused (false), as are out-of-range indices; nothing changes then.
  bool CommandVelocity(int i, double velocity, double now);
  bool CommandPosition(int i, double target, double speed, double now);
  // Drops joint i's command: it stops and holds where its reference is.
  void Stop(int i);
  void StopAll();

  // The last command's velocity after clamping (the reference velocity of the present period).
  double commanded_velocity(int i) const { return group_.velocity()(i); }
  const control::ServoGroup& group() const { return group_; }

 private:
  enum class Mode { kNone, kVelocity, kPosition };
  struct Command {
    Mode mode = Mode::kNone;
    double value = 0.0;  // velocity or target
    double speed = 0.0;  // position mode
    double stamp = 0.0;  // simulated time received
  };

  std::string name_;
  std::vector<std::string> actuators_;
  std::vector<double> max_velocity_;
  double command_timeout_;
  std::array<Command, control::kMaxGroupJoints> commands_{};
  control::ServoGroup group_;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_COMMANDED_SERVOS_H_
