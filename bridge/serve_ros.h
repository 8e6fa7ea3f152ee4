// `conchrc serve-ros`: the twin behind the real cell's ROS 1 interfaces (issue 14), as the
// vendors' own simulators stand in for their robots. It steps the twin's cell (twin::Cell and
// twin::PhysicsLoop, as `conchrc run` builds them) on simulated time, published on /clock (it sets
// /use_sim_time), paced at the bridge file's real-time factor or slower (real_time_pacer.h), and
//   accepts  Baxter JointCommand (velocity, position and raw-position modes) per limb, gripper
//            EndEffectorCommand (go {"position": 0..100}, grip, release, calibrate, stop), head
//            HeadPanCommand, /robot/set_super_enable (Bool); youBot cmd_vel (Twist), brics_actuator
//            arm velocities and positions and gripper positions (with the driver's unit strings);
//   publishes Baxter /robot/joint_states, /robot/state (AssemblyState: enabled as
//            set_super_enable last set it) and gripper EndEffectorState, the head camera Image
//            (rgb8, rendered only while someone subscribes), youBot joint_states and odom, a
//            PoseStamped per motion-capture body (the twin's true poses) and the operator's watch
//            as sensor_msgs/Imu (twin::ImuSampler);
// with the topic names, joint names, rates and limits of the bridge file (bridge_config.h).
//
// Commands are clamped to the configured limits and the joint ranges; a velocity command that is
// not renewed within command_timeout stops its joints (as Baxter's velocity mode falls back). A
// malformed command (lengths that differ, an unknown joint or one of another limb, NaN or
// infinity, a wrong unit, an unknown gripper id, torque mode) is rejected whole and counted. A
// gripper that squeezes an object with every finger holds it (bridge/grasp_holds.h). The
// operator stands at its home pose unless an extension moves it (app/serve_ros_operator.h: the
// simulated operator acting on the bridge's instructions); the objects lie where the cell puts
// them until something moves them.
//
// Frames: odom starts at the youBot's start pose (the real driver's odometry starts at zero);
// motion-capture poses are in the twin's world frame (frame_id from the bridge file).
#ifndef CONCHRC_BRIDGE_SERVE_ROS_H_
#define CONCHRC_BRIDGE_SERVE_ROS_H_

#include <cstdint>
#include <functional>
#include <string>

#include "bridge/bridge_config.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace conchrc::bridge {

struct ServeRosOptions {
  double duration = 0.0;  // simulated seconds to serve; 0: until `stop` says so
  std::string node_name = "conchrc_serve_ros";
  std::string master_uri;         // "": ROS_MASTER_URI
  double wait_for_master = 10.0;  // wall seconds to wait for the master at start
  bool camera = true;             // render and publish the head camera
  std::uint64_t seed = 1;         // the watch's noise (the only randomness here)
  bool grasp_holds = true;        // grippers hold what they squeeze (grasp_holds.h)
};

class RosNode;

// More of the cell, stepped with the twin on serve-ros's thread (the simulated operator).
class ServeRosExtension {
 public:
  virtual ~ServeRosExtension() = default;
  // Once, with the node up, before the first step: controllers may be added to `loop`.
  virtual void Start(twin::PhysicsLoop& loop, RosNode& node) = 0;
  // After every physics step (the node's callbacks of this step have run).
  virtual void AfterStep() = 0;
};

struct ServeRosStats {
  long long steps = 0;
  double simulated_seconds = 0.0;
  double wall_seconds = 0.0;
  long long commands_accepted = 0;
  long long commands_rejected = 0;  // malformed, never acted on
  long long frames_malformed = 0;   // bytes that were no message (bridge/ros_wire.h), dropped
  long long joint_states_published = 0;
  long long images_published = 0;
  long long grasp_holds = 0;  // objects a gripper took hold of (grasp_holds.h)
  long long grasp_releases = 0;
  // [s] wall time the twin fell behind the real-time factor and did not make up (it goes on at
  // the factor after a hold-up instead of racing simulated time ahead)
  double behind_seconds = 0.0;
};

// Serves until `duration` of simulated time has passed or `stop()` returns true (polled every
// physics step), then returns with the robots stopped. Throws BridgeConfigError (naming the
// bridge file's key) when the config does not fit the cell (an unmapped or unknown joint, an
// unknown body or camera), RosError when there is no master, std::runtime_error on a MuJoCo
// warning.
ServeRosStats ServeRos(const twin::Cell& cell, const BridgeConfig& config,
                       const ServeRosOptions& options, const std::function<bool()>& stop,
                       ServeRosExtension* extension = nullptr);

}  // namespace conchrc::bridge

#endif  // CONCHRC_BRIDGE_SERVE_ROS_H_
