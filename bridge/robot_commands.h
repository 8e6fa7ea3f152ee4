// The robots' command messages of `conchrc serve-ros` (bridge/serve_ros.h) acted on in the twin:
// the twin's joints of each robot as commanded servo sets (bridge/commanded_servos.h: one limb, a
// gripper, the head, the youBot's arm, gripper and base), built from the bridge file's joint
// mappings, and each message checked whole and then applied to its set.
//
// A malformed command (lengths that differ, an unknown joint or one of another limb, NaN or
// infinity, a wrong unit, an unknown gripper id, torque mode) is rejected whole and counted;
// while Baxter is disabled (/robot/set_super_enable false) its joints hold and its commands are
// refused. Command times are the loop's simulated time. Runs on serve-ros's thread (the node's
// callbacks run inside its Spin).
#ifndef CONCHRC_BRIDGE_ROBOT_COMMANDS_H_
#define CONCHRC_BRIDGE_ROBOT_COMMANDS_H_

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/commanded_servos.h"
#include "bridge/ros_messages.h"
#include "bridge/twin_messages.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::bridge {

// Speed of a finger servo towards a gripper command [m/s]: Baxter's electric gripper closes its
// 42 mm stroke in well under a second; the URDF's 5 m/s is no physical speed. An assumption.
inline constexpr double kFingerSpeed = 0.05;

// A few twin joints of one robot commanded together (one limb, a gripper, the base), with the
// robot's names for them.
struct ServoSet {
  CommandedServos* servos = nullptr;  // owned by the loop's controller manager
  std::vector<std::string> robot_names;
  // The index of `robot_name` in the set, -1 when it is not one of its joints.
  int IndexOf(const std::string& robot_name) const;
};

// What a Baxter gripper's EndEffectorState reports beyond the joints.
struct GripperStatus {
  std::uint8_t calibrated = 1;  // the twin's gripper needs no calibration
  bool closing = false;
  EndEffectorStateMsg last;  // command echo fields
};

class RobotCommands {
 public:
  // Adds the servo sets to `loop`'s controllers (left limb, left gripper, right limb, right
  // gripper, head, youBot arm, youBot gripper, base). Throws BridgeConfigError naming the bridge
  // file's key when a mapped joint is not one of that robot's in the cell, or a joint the sets
  // need has no mapping.
  RobotCommands(const twin::Cell& cell, const BridgeConfig& config, twin::PhysicsLoop& loop);
  RobotCommands(const RobotCommands&) = delete;
  RobotCommands& operator=(const RobotCommands&) = delete;

  // side: 0 left, 1 right. Baxter JointCommand for one limb (velocity, position and
  // raw-position modes), checked whole before any joint is commanded.
  void OnLimb(int side, const JointCommandMsg& m);
  // Baxter EndEffectorCommand: go {"position": 0..100}, grip, release, calibrate, stop.
  void OnGripper(int side, const EndEffectorCommandMsg& m);
  // /robot/set_super_enable: disabled, Baxter's joints stop and hold and its commands are refused
  // (counted) until it is enabled again. Enabled at start, as the twin's robots are.
  void OnEnable(const BoolMsg& m);
  void OnHeadPan(const HeadPanCommandMsg& m);
  // youBot cmd_vel (base frame), applied every step by ApplyTwist while fresh.
  void OnTwist(const TwistMsg& m);
  // brics_actuator values for the youBot's arm (`gripper` false) or gripper: a value whose unit
  // is not `unit` is dropped (counted), as the youBot driver does; an unknown joint or a
  // non-finite value rejects the whole message.
  void OnArmVelocities(const JointVelocitiesMsg& m);
  void OnArmPositions(const JointPositionsMsg& m);
  void OnGripperPositions(const JointPositionsMsg& m);

  // Before each step: the last cmd_vel, rotated from the base frame into the placement frame of
  // the twin's planar joints by the current heading, clamped to the linear limit.
  void ApplyTwist();
  // Every command dropped, every servo holds (the end of serving).
  void StopAll();

  const ServoSet& gripper(int side) const { return grippers_[static_cast<std::size_t>(side)]; }
  const GripperStatus& gripper_status(int side) const {
    return gripper_status_[static_cast<std::size_t>(side)];
  }
  const PlanarBase& base_joints() const { return base_joints_; }
  // Whether Baxter is enabled (/robot/set_super_enable; true at start).
  bool baxter_enabled() const { return baxter_enabled_; }
  long long accepted() const { return accepted_; }
  long long rejected() const { return rejected_; }

 private:
  void CheckMappings(const std::string& robot, const std::vector<JointMapping>& mappings,
                     const std::string& key) const;
  ServoSet MakeSet(const std::string& robot, const std::string& name,
                   const std::vector<std::string>& joints,
                   const std::vector<JointMapping>& mappings, const std::string& key,
                   double max_velocity);
  void OnJointValues(ServoSet& set, const std::vector<JointValueMsg>& values,
                     const std::string& unit, bool velocity);
  void Count(bool accepted) { ++(accepted ? accepted_ : rejected_); }

  const twin::Cell& cell_;
  const BridgeConfig& config_;
  twin::PhysicsLoop& loop_;
  std::vector<ServoSet> limbs_, grippers_;  // left, right
  ServoSet head_, youbot_arm_, youbot_gripper_, base_;
  std::array<GripperStatus, 2> gripper_status_;
  PlanarBase base_joints_;
  bool baxter_enabled_ = true;
  std::optional<TwistMsg> twist_;
  double twist_stamp_ = 0.0;
  long long accepted_ = 0, rejected_ = 0;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_ROBOT_COMMANDS_H_
