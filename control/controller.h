// The controller interface, shaped like a ros2_control controller.
//
// A controller claims actuators by name; Start resolves the names to ids and sizes every buffer;
// Update runs at the control rate on simulated time. Update never throws, never allocates and
// never reads the wall clock: it returns a status instead (the physics loop must not be broken
// by a controller).
#ifndef CONCHRC_CONTROL_CONTROLLER_H_
#define CONCHRC_CONTROL_CONTROLLER_H_

#include <mujoco/mujoco.h>

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

namespace conchrc::control {

// What a controller reports after each update.
enum class Status {
  kRunning,  // moving towards its goal
  kDone,     // goal reached (or no goal): holding
  kFailed,   // gave up; see FailureReason
};

enum class FailureReason {
  kNone,
  kInvalidGoal,  // a goal with NaN, or a joint goal outside the joint range
  kStalled,      // no progress towards the goal for the configured stall time (unreachable)
  kNumerical,    // the solver produced a non-finite command
};

struct UpdateResult {
  Status status = Status::kDone;
  FailureReason reason = FailureReason::kNone;
};

// What a controller commands one actuator over the coming control period, in joint coordinates,
// for hardware that takes joint velocities or positions (the real robots: hardware_interface.h)
// rather than the twin's ctrl: the rate of the servo reference (rad/s or m/s) and the reference
// at the end of the period (rad or m). `set` tells an actuator some controller commands.
struct ActuatorCommand {
  double velocity = 0.0;
  double position = 0.0;
  bool set = false;
};

std::string_view ToString(Status status);
std::string_view ToString(FailureReason reason);

// A controller configuration that does not fit the model (unknown actuator or site names, an
// actuator that is not a position servo on a 1-dof joint, an invalid option, two controllers
// claiming one actuator). Bad user input: the CLI maps std::invalid_argument to exit code 2.
class ControllerConfigError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

class Controller {
 public:
  Controller() = default;
  virtual ~Controller() = default;
  Controller(const Controller&) = delete;
  Controller& operator=(const Controller&) = delete;

  // A name for messages (unique within a manager is advisable but not required).
  virtual std::string_view name() const = 0;

  // The actuator names this controller writes (data->ctrl); valid before Start.
  virtual std::span<const std::string> claimed_actuators() const = 0;

  // Resolves names against `model`, sizes all buffers and starts holding the configuration in
  // `data` (whose kinematics must be current, for example after mj_forward). Throws
  // ControllerConfigError naming the controller and the offending name. May be called again
  // (for a new model of the same layout).
  virtual void Start(const mjModel& model, const mjData& data) = 0;

  // One control step at simulated time `t` (s) with control period `dt` (s). Preconditions:
  // Start has run with this model; data's kinematics (mj_kinematics, mj_comPos) match
  // data->qpos (ControllerManager ensures it). Writes data->ctrl of the claimed actuators only.
  // Never throws, never allocates, never reads the wall clock.
  virtual UpdateResult Update(double t, double dt, const mjModel& model, mjData* data) = 0;

  // At every physics step between two control ticks (ControllerManager calls it; data holds
  // the state at the start of the step, after mj_step1 when the caller splits the step): moves
  // the servo references on along the last command and guards the measured speeds at the
  // physics rate. Writes data->ctrl of the claimed actuators only. Never throws, never
  // allocates, never reads the wall clock. The default does nothing (ctrl held).
  virtual void Substep(const mjModel& /*model*/, mjData* /*data*/) {}

  // After an Update, on hardware whose cycle is a whole control period (the real robots:
  // hardware_interface.h): moves the servo references to the end of the period, as the
  // Substeps of the period would, without their guard of the measured speeds. There is no new
  // measurement within the period: the mirror's velocities are the ones the Update read, and
  // guarding the same sample at every substep compounded the governor's braking (with a few
  // periods of command latency it rang at full amplitude; docs/bridge.md). The default does
  // nothing.
  virtual void FinishPeriod(const mjModel& /*model*/, mjData* /*data*/) {}

  // After an Update: the command of each claimed actuator into by_actuator[actuator id] (the
  // span covers every actuator of the model). Never throws, never allocates. The default
  // exports nothing (a controller whose actuators no hardware but the twin's drives).
  virtual void ExportCommands(std::span<ActuatorCommand> /*by_actuator*/) const {}
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_CONTROLLER_H_
