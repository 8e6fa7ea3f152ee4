// The real robots behind control::HardwareInterface (hardware_interface.h): the twin's mjData
// becomes a mirror of the cell, and the controllers' commands go out to the robots, limited.
//
// Input (from a transport such as bridge/ros_hardware, between cycles, on the loop's thread):
// measured joint states per twin joint (SetJoint), the youBot base's planar pose from odometry
// (SetBasePose), tracked bodies' poses from motion capture (SetBodyPose), the time (SetTime),
// the operator's confirmation (Confirm). Stamps and times are seconds on one clock.
//
// Read, once per control period: data->time = the time now; every group's newest state stamp
// (the oldest of its joints') goes to the StateWatchdog (max_age, default 0.1 s); the measured
// joint positions and velocities and the tracked bodies' poses are written into data
// (qpos, qvel; nothing integrates them) and mj_fwdPosition brings kinematics and contacts up to
// date (the grasp check reads the mirrored fingers touching the mirrored object); the bias,
// applied and constraint forces are zero (the robots' own joint loops and gravity compensation
// carry the load, so the controllers see no static offset). Each joint
// measured anew is compared with the twin's prediction of it from the last period
// (DivergenceMonitor). Stale (the watchdog not running): kStale, the controllers do not run.
//
// Write: stale: a stop frame (every velocity group zero; gripper groups send nothing, so they
// hold). On a control tick: per command group, from the controllers' exported commands
// (ActuatorCommand: the servo reference's rate and its position at the end of the period) --
//  - joint velocity (Baxter's limbs in velocity mode, the youBot's arm): v = rate +
//    position_gain * (reference - predicted), a velocity-mode robot then follows the reference
//    as the twin's position servo does, drift corrected; then CommandLimiter (0.6 rad/s,
//    joint ranges, NaN -> zero). `predicted` is where the joint is at the period's end: the
//    measured position, plus the frames still in flight (sent, not yet carried out in the
//    measured state: a Smith predictor), plus this frame's rate over the period. Which frames
//    are in flight is measured, per group: the robot's reported velocity matches the frame it
//    was carrying out when measured, so the frames sent after that one are in flight (the best
//    match among the last kFramesKept frames over the recent measurements; none until that many
//    were sent). The correction used to hold the measured position (of the period's start) to
//    the reference at the period's end: a robot acting N periods late was pushed on to where
//    its reference would be N + 1 periods on, and at every stop it overshot by that and the
//    position gain took it back (the youBot arm's 0.8 rad turn, 2 periods late: 8.9 mrad past
//    its goal, 1.89-1.96 s against the twin's 1.56 s; 1.61-1.64 s now);
//  - base velocity (the youBot's cmd_vel): the same on the base joints (x, y, yaw in the
//    world), limited to 0.4 m/s and 0.3 rad/s, turned into the base's own frame;
//  - gripper position: the reference, clamped to the finger range (NaN: the measured position).
// The references are the twin's one-period-ahead predictions for the divergence monitor.
//
// Every actuator's joint is a hinge or slide with a position servo (ServoGroup's rules). The
// mirror and its sink must outlive the cycle that runs them. Does not allocate in Read/Write.
#ifndef CONCHRC_CONTROL_MIRROR_HARDWARE_H_
#define CONCHRC_CONTROL_MIRROR_HARDWARE_H_

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <span>
#include <string>
#include <vector>

#include "control/command_limiter.h"
#include "control/divergence_monitor.h"
#include "control/execution_manager.h"
#include "control/hardware_interface.h"
#include "control/servo_group.h"
#include "control/state_watchdog.h"

namespace conchrc::control {

enum class CommandKind { kJointVelocity, kBaseVelocity, kGripperPosition };

struct CommandGroupConfig {
  std::string name;  // the transport's key (e.g. baxter_left_arm)
  CommandKind kind = CommandKind::kJointVelocity;
  // The twin's actuators, one per joint, in the robot's order (kBaseVelocity: base_x, base_y,
  // base_theta). At most kMaxGroupJoints.
  std::vector<std::string> actuators;
};

struct MirrorConfig {
  std::vector<CommandGroupConfig> groups;
  // Joints measured and mirrored but commanded by no group (Baxter's head_pan).
  std::vector<std::string> extra_joints;
  // Free bodies placed at their motion-capture poses (objects, boxes).
  std::vector<std::string> tracked_bodies;
  // The body the base joints move (its world pose at zero joints is the odometry's origin).
  std::string base_body;
  double position_gain = 5.0;    // 1/s, >= 0 (< 1 / control period)
  double control_period = 0.01;  // s, > 0: the period of the first tick (then as measured)
  WatchdogConfig watchdog;
  CommandLimits limits;
  DivergenceConfig divergence;
};

// One group's command of a frame. values: kJointVelocity rad/s (or m/s) per joint;
// kBaseVelocity vx, vy (m/s, in the base's frame: x forward) and wz (rad/s); kGripperPosition m
// per finger. `send` false: nothing for this group in this frame (grippers during a stop).
struct GroupCommand {
  CommandKind kind = CommandKind::kJointVelocity;
  bool send = false;
  int size = 0;
  std::array<double, kMaxGroupJoints> values{};
};

struct CommandFrame {
  double time = 0.0;                     // s
  bool stop = false;                     // the watchdog holds the robots: every velocity zero
  std::span<const GroupCommand> groups;  // one per MirrorConfig::groups entry, in order
};

// Where the frames go (the ROS publishers, or a test's robot).
class CommandSink {
 public:
  virtual ~CommandSink() = default;
  virtual void Send(const CommandFrame& frame) = 0;
};

// The cell's command groups from the controllers' names (the cell's, twin::Cell::controller_names):
// joint
// velocities "baxter_left_arm", "baxter_right_arm", "youbot_arm"; finger positions
// "baxter_left_gripper", "baxter_right_gripper", "youbot_gripper"; base velocities
// "youbot_base"; the base body as the names give it. The other options keep their defaults.
MirrorConfig MirrorConfigFor(const ControllerNames& names);

class MirrorHardware final : public HardwareInterface {
 public:
  // Resolves every name against `model` (whose home configuration `data` holds, kinematics
  // current: the base origin is read from it). Throws ControllerConfigError (an
  // std::invalid_argument) naming the group and the name that does not fit, or an option out of
  // range.
  MirrorHardware(const mjModel& model, const mjData& data, MirrorConfig config, CommandSink* sink);

  // --- the transport's input -------------------------------------------------------------
  // Index of the measured twin joint `name` (a group's actuator's joint or an extra joint),
  // -1 if the mirror does not measure it.
  int joint_index(const std::string& name) const;
  int body_index(const std::string& name) const;
  int group_index(const std::string& name) const;
  // Measured state of joint `index` at `stamp` (s). Values are taken as given: validate
  // messages first (state_validator.h).
  void SetJoint(int index, double position, double velocity, double stamp);
  // The base's odometry: planar world pose (m, m, rad) and its velocity in the base's own
  // frame (m/s, m/s, rad/s). Sets the base group's joints (no-op without a base group).
  void SetBasePose(double x, double y, double yaw, double vx, double vy, double wz, double stamp);
  // A tracked body's world pose (position m, orientation unit quaternion).
  void SetBodyPose(int index, const Eigen::Vector3d& position, const Eigen::Quaterniond& rotation,
                   double stamp);
  void SetTime(double now) { now_ = now; }
  // The operator confirms after a trip (StateWatchdog::Confirm).
  bool Confirm() { return watchdog_.Confirm(); }

  // --- HardwareInterface ------------------------------------------------------------------
  ReadStatus Read(const mjModel& model, mjData* data) override;
  bool Write(const mjModel& model, mjData* data, const CycleCommands& commands) override;
  bool takes_exported_commands() const override { return true; }
  bool cycle_is_control_period() const override { return true; }

  const StateWatchdog& watchdog() const { return watchdog_; }
  DivergenceMonitor& divergence() { return divergence_; }
  const CommandLimiter& limiter() const { return limiter_; }
  // The frame sent last (its groups valid until the next Write).
  const CommandFrame& last_frame() const { return frame_; }
  long long frames_sent() const { return frames_; }
  // How many of group `group`'s newest frames the robot had not carried out in the state
  // measured last (the file comment; 0 for a gripper group).
  int frames_in_flight(int group) const { return sent_[static_cast<size_t>(group)].in_flight; }
  const std::vector<std::string>& joint_names() const { return joint_names_; }
  const MirrorConfig& config() const { return config_; }

 private:
  struct Joint {
    int qpos = -1, dof = -1;
    JointRange range;
    double position = 0.0, velocity = 0.0, stamp = 0.0;
    bool seen = false;
    bool fresh = false;  // measured since the last Read
  };
  struct Group {
    CommandKind kind = CommandKind::kJointVelocity;
    int size = 0;
    std::array<int, kMaxGroupJoints> actuator{};
    std::array<int, kMaxGroupJoints> joint{};  // index into joints_
  };
  struct Body {
    int qpos = -1, dof = -1;
    Eigen::Vector3d position = Eigen::Vector3d::Zero();
    Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
    bool seen = false;
  };
  int AddJoint(const mjModel& model, int joint_id, const std::string& owner);
  void WriteGroup(size_t g, const CycleCommands& commands, double dt, GroupCommand* out);
  void Send(bool stop);
  // The frames a velocity group sent, newest first, and how many of them the robot had not yet
  // carried out in the state measured last (the file comment).
  static constexpr int kFramesKept = 8;
  struct Sent {
    std::array<std::array<double, kMaxGroupJoints>, kFramesKept> velocity{};  // joint coordinates
    std::array<double, kFramesKept> time{};   // when each was sent, s
    std::array<double, kFramesKept> score{};  // by frames in flight: the velocities' misfit
    int count = 0;                            // frames kept
    int newest = -1;                          // ring index of the newest
    int in_flight = 0;
    const std::array<double, kMaxGroupJoints>& Ago(int i) const {
      return velocity[static_cast<size_t>((newest - i + kFramesKept) % kFramesKept)];
    }
    double TimeAgo(int i) const {
      return time[static_cast<size_t>((newest - i + kFramesKept) % kFramesKept)];
    }
  };
  // Records the velocities of group g's frame sent at now_ (joint coordinates).
  void Record(size_t g, const std::array<double, kMaxGroupJoints>& velocity);
  // Which of group g's frames its freshly measured velocities match (Read).
  void MatchInFlight(size_t g);

  MirrorConfig config_;
  CommandSink* sink_;
  std::vector<std::string> joint_names_;
  std::vector<Joint> joints_;
  std::vector<Group> groups_;
  std::vector<std::string> body_names_;
  std::vector<Body> bodies_;
  int base_group_ = -1;
  double base_origin_[3] = {0.0, 0.0, 0.0};  // world x, y, yaw of the base body at zero joints
  double period_ = 0.01;                     // s, measured between ticks
  double last_tick_ = -1.0;
  double now_ = 0.0;
  StateWatchdog watchdog_;
  CommandLimiter limiter_;
  DivergenceMonitor divergence_;
  std::vector<GroupCommand> out_;
  std::vector<Sent> sent_;  // per group (velocity groups only are used)
  CommandFrame frame_;
  long long frames_ = 0;
  std::array<double, kMaxGroupJoints> scratch_q_{};
  std::array<double, kMaxGroupJoints> scratch_v_{};
  std::array<JointRange, kMaxGroupJoints> scratch_range_{};
};

}  // namespace conchrc::control

#endif  // CONCHRC_CONTROL_MIRROR_HARDWARE_H_
