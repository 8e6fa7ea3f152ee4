// The seam between the controllers and the robots they move, after ros2_control's
// hardware_interface::SystemInterface and its controller manager: once per cycle, read the
// robots' state, run the controllers, write their commands.
//
// The controllers (controller.h) read the robots' state from an mjData and write their commands
// into it (ctrl of the twin's position servos) and, for hardware that takes joint velocities or
// positions, as ActuatorCommand (Controller::ExportCommands). A HardwareInterface is what stands
// behind that mjData:
//  - the twin (twin/mujoco_hardware.h): MuJoCo's physics is the hardware. A cycle is one physics
//    step: Read is mj_step1 and the cell's gravity compensation (positions, velocities and
//    kinematics current), Write is mj_step2 (the servos take ctrl, the state integrates). The
//    controllers tick every `decimation` cycles; in between their Substep moves the servo
//    references on.
//  - the real robots (control/mirror_hardware.h): a cycle is one control period. Read copies the
//    measured joint states (and tracked object poses) into the mjData, which only mirrors them
//    (nothing integrates it); Write sends the exported commands, limited, to the robots.
// The execution manager and the controllers run unchanged over both; nothing above this
// interface knows which one runs, and no ROS type appears in it (the ROS transport lives in
// bridge/).
#ifndef CONCHRC_CONTROL_HARDWARE_INTERFACE_H_
#define CONCHRC_CONTROL_HARDWARE_INTERFACE_H_

#include <mujoco/mujoco.h>

#include <span>
#include <vector>

#include "control/controller.h"
#include "control/controller_manager.h"

namespace conchrc::control {

enum class ReadStatus {
  kOk,     // data holds the robots' present state: the controllers run
  kStale,  // no usable state (the watchdog tripped): the controllers do not run this cycle,
           // Write is told so and commands the robots to stand still
  kFailed  // the hardware cannot go on (the cycle reports false)
};

// What Write gets: whether the controllers ran a control tick this cycle (else they ran a
// substep, or not at all when Read was stale), and each actuator's exported command
// (indexed by actuator id; empty when the hardware does not take exported commands).
struct CycleCommands {
  ReadStatus read = ReadStatus::kOk;
  bool tick = false;
  std::span<const ActuatorCommand> actuators;
};

class HardwareInterface {
 public:
  HardwareInterface() = default;
  virtual ~HardwareInterface() = default;
  HardwareInterface(const HardwareInterface&) = delete;
  HardwareInterface& operator=(const HardwareInterface&) = delete;

  // Brings `data` to the robots' state at the start of the cycle (data->time included).
  // Never throws, never allocates.
  virtual ReadStatus Read(const mjModel& model, mjData* data) = 0;
  // Hands the cycle's commands to the robots. Returns false when the hardware cannot go on
  // (the twin: MuJoCo raised a warning). Never throws, never allocates.
  virtual bool Write(const mjModel& model, mjData* data, const CycleCommands& commands) = 0;
  // Whether Write reads CycleCommands::actuators (the twin's reads ctrl instead, so the cycle
  // skips the export).
  virtual bool takes_exported_commands() const = 0;
  // Whether one cycle is a whole control period (the real robots) rather than one physics step
  // (the twin). Then a tick commands the time since the last tick (the cycles' own period, not
  // the nominal one), and after it the cycle moves the controllers' servo references to the
  // period's end (Controller::FinishPeriod), as the twin's substeps do (a reference advanced by
  // one physics step per period would move at a fraction of its command).
  virtual bool cycle_is_control_period() const { return false; }
};

// One read-update-write cycle over a hardware interface: Read; unless stale, the controllers
// when a tick is due (ControllerManager::UpdateIfDue: else their Substep; for a hardware whose
// cycle is a control period, over the time since the last tick, and after it FinishPeriod); on a
// tick, their
// exported commands when the hardware takes them; Write. The manager and the hardware must
// outlive the cycle.
class ControlCycle {
 public:
  // Allocates the command buffer (model.nu entries).
  ControlCycle(const mjModel& model, ControllerManager* controllers, HardwareInterface* hardware);

  // Returns false when Read failed (Write is not called) or Write returned false. Does not
  // allocate.
  bool Run(const mjModel& model, mjData* data);

  // The last cycle's outcome of Read, and whether the controllers ticked in it.
  ReadStatus last_read() const { return last_read_; }
  bool last_tick() const { return last_tick_; }
  std::span<const ActuatorCommand> commands() const { return commands_; }
  ControllerManager& controllers() { return *controllers_; }

 private:
  ControllerManager* controllers_;
  HardwareInterface* hardware_;
  std::vector<ActuatorCommand> commands_;
  // The longest control period a tick on period hardware commands, in nominal periods.
  static constexpr double kMaxPeriods = 3.0;
  ReadStatus last_read_ = ReadStatus::kOk;
  bool last_tick_ = false;
  double last_tick_time_ = -1.0;  // data->time of the last tick; < 0: none since a pause
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_HARDWARE_INTERFACE_H_
