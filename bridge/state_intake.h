// The robots' state messages as the bridge takes them in (issue 14), without ROS: what
// bridge/ros_hardware.h's subscriptions hand over is checked here and only then written into
// control::MirrorHardware, so the part of the bridge that reads the network can be exercised,
// and fuzzed (fuzz/bridge_messages_fuzz.cc, issue 20), without a master.
//
// - JointState (Baxter's /robot/joint_states, the youBot's joint_states): checked whole by a
//   control::StateValidator per robot against the bridge file's joint maps (wrong lengths,
//   unknown or repeated names, NaN, stale stamps are rejected and counted, never mirrored).
// - Odometry (the youBot's odom): its pose and twist finite and its stamp fresh, else rejected and
//   counted. Relative to where the base started (a real youBot's odom, and serve-ros's): its
//   origin is the base body's pose in the twin's home configuration.
// - PoseStamped per tracked body (motion capture, the twin's world frame): a finite position, a
//   finite orientation that can be normalised, a fresh stamp, else rejected and counted.
//
// Stamps: every message stamp is taken as stamp - origin on the mirror's clock, and is fresh when
// it is within the bridge file's watchdog_age of `now` (both set each cycle by the caller).
#ifndef CONCHRC_BRIDGE_STATE_INTAKE_H_
#define CONCHRC_BRIDGE_STATE_INTAKE_H_

#include <mujoco/mujoco.h>

#include <memory>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/ros_messages.h"
#include "control/execution_manager.h"
#include "control/mirror_hardware.h"
#include "control/state_validator.h"

namespace conchrc::bridge {

// The mirror's configuration from the bridge file: the execution manager's command groups, the
// paper's limits as the file gives them, the watchdog age, the divergence bound and time, the
// tracked bodies that are free bodies of `model` (the objects; the boxes stand fixed in the twin)
// and Baxter's head pan as an extra measured joint.
control::MirrorConfig MirrorConfigFromBridge(const BridgeConfig& bridge,
                                             const control::ControllerNames& names,
                                             const mjModel& model);

enum class StateSource { kBaxter, kYoubot };

struct StateIntakeCounts {
  long long joint_states = 0;  // accepted JointState messages (both robots)
  long long odometry = 0;
  long long poses = 0;
  long long rejected_odometry = 0;
  long long rejected_poses = 0;
};

class StateIntake {
 public:
  // Resolves the bridge file's joint maps against `mirror` (which must outlive this); `home`
  // (kinematics current) gives the odometry's origin. Throws BridgeConfigError naming a mapped
  // joint the mirror does not know.
  StateIntake(const BridgeConfig& config, control::MirrorHardware* mirror, const mjModel& model,
              const mjData& home);

  void OnJointState(StateSource robot, const JointStateMsg& message);
  void OnOdometry(const OdometryMsg& message);
  // `body`: the mirror's index of the tracked body (control::MirrorHardware::body_index).
  void OnPose(int body, const PoseStampedMsg& message);

  void SetTime(double now) { now_ = now; }
  void SetClockOrigin(double origin) { origin_ = origin; }

  const StateIntakeCounts& counts() const { return counts_; }
  const control::StateValidator& validator(StateSource robot) const {
    return robot == StateSource::kBaxter ? *baxter_validator_ : *youbot_validator_;
  }
  long long rejected_total() const;

 private:
  struct RobotJoints {
    std::vector<std::string> robot;  // names in the robot's messages, validator order
    std::vector<int> mirror;         // the mirror's joint index of each
  };
  // The stamp on the mirror's clock, or NaN when it is not finite or not fresh.
  double FreshStamp(double stamp) const;

  const BridgeConfig& config_;
  control::MirrorHardware* mirror_;
  double now_ = 0.0;
  double origin_ = 0.0;
  double odom_origin_[3] = {0.0, 0.0, 0.0};  // world x, y, yaw of the odometry's zero
  RobotJoints baxter_, youbot_;
  std::unique_ptr<control::StateValidator> baxter_validator_, youbot_validator_;
  StateIntakeCounts counts_;
};

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_STATE_INTAKE_H_
