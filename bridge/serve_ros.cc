#include "bridge/serve_ros.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bridge/grasp_holds.h"
#include "bridge/real_time_pacer.h"
#include "bridge/robot_commands.h"
#include "bridge/ros_node.h"
#include "bridge/twin_messages.h"
#include "twin/egl_context.h"
#include "twin/imu_sampler.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::bridge {
namespace {

class Server {
 public:
  Server(const twin::Cell& cell, const BridgeConfig& config, const ServeRosOptions& options)
      : cell_(cell),
        config_(config),
        options_(options),
        loop_(cell, 1.0 / config.control_rate),
        commands_(cell, config, loop_) {
    for (const JointMapping& m : config.baxter.joints) baxter_state_.push_back(MakeStateJoint(m));
    for (const JointMapping& m : config.youbot.joints) youbot_state_.push_back(MakeStateJoint(m));
    for (const BodyMapping& body : config.motion_capture.bodies) {
      const int id = cell.BodyId(body.twin);
      if (id < 0) {
        throw BridgeConfigError(config.source + ":" + std::to_string(body.line) +
                                ": motion_capture.bodies." + body.mocap + ": '" + body.twin +
                                "' is not a body of the twin's cell");
      }
      mocap_bodies_.push_back(id);
    }
    const mjData& data = *loop_.data();
    const PlanarBase& base = commands_.base_joints();
    odom_origin_ = {data.qpos[base.x_qpos], data.qpos[base.y_qpos], data.qpos[base.theta_qpos]};
  }

  ServeRosStats Run(const std::function<bool()>& stop, ServeRosExtension* extension) {
    RosNode node(options_.node_name, options_.master_uri, options_.wait_for_master);
    node.SetParam("/use_sim_time", true);
    Advertise(node);
    std::vector<Subscription> subscriptions = Subscribe(node);
    std::optional<twin::EglContext> context;
    std::unique_ptr<twin::OffscreenRenderer> renderer;
    int camera_id = -1;
    if (options_.camera) {
      context.emplace();
      renderer = std::make_unique<twin::OffscreenRenderer>(*context, loop_.cell().render_model());
      try {
        camera_id = renderer->CameraId(config_.baxter.camera);
        renderer->CheckSize(config_.baxter.camera_width, config_.baxter.camera_height);
      } catch (const std::invalid_argument& error) {
        throw BridgeConfigError(config_.source + ": baxter.camera: " + error.what());
      }
    }
    twin::ImuSamplerConfig imu_config;
    imu_config.seed = options_.seed;
    twin::ImuSampler imu(loop_.model(), imu_config, loop_.time());

    std::optional<GraspHolds> holds;
    if (options_.grasp_holds) holds.emplace(cell_, loop_.model());
    if (extension != nullptr) extension->Start(loop_, node);
    const double t0 = loop_.time();
    const auto wall0 = std::chrono::steady_clock::now();
    Schedule clock(t0, config_.clock_rate), states(t0, config_.joint_state_rate),
        mocap(t0, config_.motion_capture.rate), camera(t0, config_.baxter.camera_rate);
    clock_.Publish({t0});
    while (!(stop && stop()) && node.ok()) {
      if (options_.duration > 0.0 && loop_.time() - t0 >= options_.duration - 1e-9) break;
      node.Spin();
      commands_.ApplyTwist();
      if (!loop_.Step()) throw std::runtime_error("MuJoCo warning: " + loop_.warnings());
      ++stats_.steps;
      if (holds) holds->Update(loop_.mutable_model(), *loop_.data());
      if (extension != nullptr) extension->AfterStep();
      const double t = loop_.time();
      if (const std::optional<perception::ImuSample> sample = imu.Poll(*loop_.data())) {
        imu_.Publish(WatchImu(*sample, config_.operator_imu.frame_id));
      }
      if (clock.Due(t)) clock_.Publish({t});
      if (states.Due(t)) PublishStates(t);
      if (mocap.Due(t)) PublishMocap(t);
      // rendering is the costly part (about 0.1 s per 800x800 frame on a software renderer):
      // only when someone subscribes to the camera
      if (renderer && camera.Due(t) && image_.subscribers() > 0) {
        PublishImage(renderer.get(), camera_id, t);
      }
      Pace(t - t0, wall0);
    }
    // the robots stop first: every command dropped, the servos hold
    commands_.StopAll();
    stats_.commands_accepted = commands_.accepted();
    stats_.commands_rejected = commands_.rejected();
    stats_.frames_malformed = node.malformed();
    if (holds) {
      stats_.grasp_holds = holds->holds();
      stats_.grasp_releases = holds->releases();
    }
    stats_.simulated_seconds = loop_.time() - t0;
    stats_.wall_seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    return stats_;
  }

 private:
  // Publication times k / rate after the start, on simulated time.
  struct Schedule {
    Schedule(double start, double rate) : start_(start), period_(1.0 / rate) {}
    bool Due(double t) {
      bool due = false;
      while (t + 1e-9 >= start_ + static_cast<double>(next_) * period_) {
        ++next_;
        due = true;
      }
      return due;
    }
    double start_, period_;
    long long next_ = 1;
  };

  TwinJoint MakeStateJoint(const JointMapping& m) const {
    const int id = cell_.JointId(m.twin);
    return {m.robot, cell_.model().jnt_qposadr[id], cell_.model().jnt_dofadr[id]};
  }

  void Advertise(RosNode& node) {
    const BaxterBridgeConfig& b = config_.baxter;
    // queues of a second of messages: a loaded machine delays roscpp's sending threads, and a
    // state dropped from a full queue is a gap for every subscriber
    const int second = static_cast<int>(std::ceil(config_.joint_state_rate));
    clock_ = node.Advertise<ClockMsg>("/clock", static_cast<int>(std::ceil(config_.clock_rate)));
    baxter_states_ = node.Advertise<JointStateMsg>(b.joint_states, second);
    gripper_states_[0] = node.Advertise<EndEffectorStateMsg>(b.left_gripper_state, second);
    gripper_states_[1] = node.Advertise<EndEffectorStateMsg>(b.right_gripper_state, second);
    assembly_state_ = node.Advertise<AssemblyStateMsg>(b.state, second);
    image_ = node.Advertise<ImageMsg>(b.head_camera, 2);
    youbot_states_ = node.Advertise<JointStateMsg>(config_.youbot.joint_states, second);
    odom_ = node.Advertise<OdometryMsg>(config_.youbot.odom, second);
    imu_ = node.Advertise<ImuMsg>(config_.operator_imu.topic, 50);
    const MotionCaptureConfig& m = config_.motion_capture;
    for (const BodyMapping& body : m.bodies) {
      poses_.push_back(node.Advertise<PoseStampedMsg>(
          m.topic_prefix + (m.topic_prefix == "/" ? "" : "/") + body.mocap + "/" + m.topic_suffix,
          static_cast<int>(std::ceil(m.rate))));
    }
  }

  std::vector<Subscription> Subscribe(RosNode& node) {
    const BaxterBridgeConfig& b = config_.baxter;
    const YoubotBridgeConfig& y = config_.youbot;
    std::vector<Subscription> s;
    s.push_back(node.Subscribe<JointCommandMsg>(
        b.left_joint_command, 10, [this](const JointCommandMsg& m) { commands_.OnLimb(0, m); }));
    s.push_back(node.Subscribe<JointCommandMsg>(
        b.right_joint_command, 10, [this](const JointCommandMsg& m) { commands_.OnLimb(1, m); }));
    s.push_back(node.Subscribe<EndEffectorCommandMsg>(
        b.left_gripper_command, 10,
        [this](const EndEffectorCommandMsg& m) { commands_.OnGripper(0, m); }));
    s.push_back(node.Subscribe<EndEffectorCommandMsg>(
        b.right_gripper_command, 10,
        [this](const EndEffectorCommandMsg& m) { commands_.OnGripper(1, m); }));
    s.push_back(
        node.Subscribe<BoolMsg>(b.enable, 10, [this](const BoolMsg& m) { commands_.OnEnable(m); }));
    s.push_back(node.Subscribe<HeadPanCommandMsg>(
        b.head_pan, 10, [this](const HeadPanCommandMsg& m) { commands_.OnHeadPan(m); }));
    s.push_back(node.Subscribe<TwistMsg>(y.cmd_vel, 10,
                                         [this](const TwistMsg& m) { commands_.OnTwist(m); }));
    s.push_back(node.Subscribe<JointVelocitiesMsg>(
        y.arm_velocity_command, 10,
        [this](const JointVelocitiesMsg& m) { commands_.OnArmVelocities(m); }));
    s.push_back(node.Subscribe<JointPositionsMsg>(
        y.arm_position_command, 10,
        [this](const JointPositionsMsg& m) { commands_.OnArmPositions(m); }));
    s.push_back(node.Subscribe<JointPositionsMsg>(
        y.gripper_position_command, 10,
        [this](const JointPositionsMsg& m) { commands_.OnGripperPositions(m); }));
    return s;
  }

  void PublishStates(double t) {
    baxter_states_.Publish(JointStates(*loop_.data(), baxter_state_, t));
    youbot_states_.Publish(JointStates(*loop_.data(), youbot_state_, t));
    stats_.joint_states_published += 2;
    // Baxter's /robot/state: enabled and ready as /robot/set_super_enable last set it (the twin
    // has no e-stop and no fault to report)
    AssemblyStateMsg assembly;
    assembly.enabled = assembly.ready = commands_.baxter_enabled();
    assembly_state_.Publish(assembly);
    const mjData& d = *loop_.data();
    for (int side = 0; side < 2; ++side) {
      const ServoSet& g = commands_.gripper(side);
      const GripperStatus& status = commands_.gripper_status(side);
      EndEffectorStateMsg m = status.last;
      m.timestamp = t;
      m.id = config_.baxter.gripper_id;
      m.enabled = m.ready = 1;
      m.calibrated = status.calibrated;
      double opening = 0.0;
      bool moving = false;
      for (int i = 0; i < g.servos->size(); ++i) {
        const control::ServoGroup& group = g.servos->group();
        opening += d.qpos[group.qpos_address(i)] / group.upper(i) / g.servos->size();
        moving = moving || std::abs(d.qvel[group.dof_address(i)]) > 1e-3;
      }
      m.position = static_cast<float>(std::clamp(opening, 0.0, 1.0) * 100.0);
      m.moving = moving;
      m.gripping = status.closing && !moving && m.position > 2.0f;  // stopped on something
      m.state = "{}";
      gripper_states_[static_cast<std::size_t>(side)].Publish(m);
    }
    odom_.Publish(BaseOdometry(d, commands_.base_joints(), odom_origin_, config_.youbot.odom_frame,
                               config_.youbot.base_frame, t));
  }

  void PublishMocap(double t) {
    // after mj_step xpos and xquat are those of the state before the step
    const double stamp = t - cell_.model().opt.timestep;
    for (std::size_t i = 0; i < mocap_bodies_.size(); ++i) {
      poses_[i].Publish(
          BodyPose(*loop_.data(), mocap_bodies_[i], config_.motion_capture.frame_id, stamp));
    }
  }

  void PublishImage(twin::OffscreenRenderer* renderer, int camera_id, double t) {
    const twin::Frame frame = renderer->RenderCameraId(
        loop_.data(), camera_id, config_.baxter.camera_width, config_.baxter.camera_height);
    image_.Publish(RgbImage(frame.bgr, config_.baxter.camera, t));
    ++stats_.images_published;
  }

  // Keeps simulated time at real_time_factor x wall time or below (bridge/real_time_pacer.h).
  void Pace(double simulated, std::chrono::steady_clock::time_point wall0) {
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    const double wait = pacer_.Wait(simulated, wall);
    stats_.behind_seconds = pacer_.behind();
    if (wait > 5e-4) std::this_thread::sleep_for(std::chrono::duration<double>(wait));
  }

  const twin::Cell& cell_;
  const BridgeConfig& config_;
  ServeRosOptions options_;
  twin::PhysicsLoop loop_;
  RobotCommands commands_;  // after loop_: it adds its servos to the loop's controllers
  std::vector<TwinJoint> baxter_state_, youbot_state_;
  std::vector<int> mocap_bodies_;
  std::array<double, 3> odom_origin_{};
  Publisher<ClockMsg> clock_;
  Publisher<JointStateMsg> baxter_states_, youbot_states_;
  std::array<Publisher<EndEffectorStateMsg>, 2> gripper_states_;
  Publisher<AssemblyStateMsg> assembly_state_;
  Publisher<ImageMsg> image_;
  Publisher<OdometryMsg> odom_;
  Publisher<ImuMsg> imu_;
  std::vector<Publisher<PoseStampedMsg>> poses_;
  ServeRosStats stats_;
  RealTimePacer pacer_{config_.real_time_factor};
};

}  // namespace

ServeRosStats ServeRos(const twin::Cell& cell, const BridgeConfig& config,
                       const ServeRosOptions& options, const std::function<bool()>& stop,
                       ServeRosExtension* extension) {
  Server server(cell, config, options);
  return server.Run(stop, extension);
}

}  // namespace conchrc::bridge
