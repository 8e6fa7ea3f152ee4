#include "bridge/serve_ros.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <thread>
#include <vector>

#include "bridge/commanded_servos.h"
#include "bridge/grasp_holds.h"
#include "bridge/ros_node.h"
#include "bridge/twin_messages.h"
#include "twin/egl_context.h"
#include "twin/imu_sampler.h"
#include "twin/offscreen_renderer.h"
#include "twin/physics_loop.h"

namespace conchrc::bridge {
namespace {

// Speed of a finger servo towards a gripper command [m/s]: Baxter's electric gripper closes its
// 42 mm stroke in well under a second; the URDF's 5 m/s is no physical speed. An assumption.
constexpr double kFingerSpeed = 0.05;

// A few twin joints of one robot commanded together (one limb, a gripper, the base), with the
// robot's names for them.
struct ServoSet {
  CommandedServos* servos = nullptr;
  std::vector<std::string> robot_names;
  int IndexOf(const std::string& robot_name) const {
    for (std::size_t i = 0; i < robot_names.size(); ++i) {
      if (robot_names[i] == robot_name) return static_cast<int>(i);
    }
    return -1;
  }
};

struct GripperStatus {
  std::uint8_t calibrated = 1;  // the twin's gripper needs no calibration
  bool closing = false;
  EndEffectorStateMsg last;  // command echo fields
};

class Server {
 public:
  Server(const twin::Cell& cell, const BridgeConfig& config, const ServeRosOptions& options)
      : cell_(cell), config_(config), options_(options), loop_(cell, 1.0 / config.control_rate) {
    const BaxterBridgeConfig& baxter = config.baxter;
    const YoubotBridgeConfig& youbot = config.youbot;
    CheckMappings("baxter", baxter.joints, "baxter.joints");
    CheckMappings("youbot", youbot.joints, "youbot.joints");
    const double arm = config.limits.arm_joint_velocity;
    for (const char* side : {"left", "right"}) {
      std::vector<std::string> joints;
      for (const char* j : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}) {
        joints.push_back(std::string(side) + "_" + j);
      }
      limbs_.push_back(MakeSet("baxter", std::string("baxter_") + side + "_arm", joints,
                               baxter.joints, "baxter.joints", arm));
      const std::string gripper = std::string(side) + "_gripper_";
      grippers_.push_back(MakeSet("baxter", std::string("baxter_") + side + "_gripper",
                                  {gripper + "l_finger_joint", gripper + "r_finger_joint"},
                                  baxter.joints, "baxter.joints", kFingerSpeed));
    }
    head_ = MakeSet("baxter", "baxter_head", {"head_pan"}, baxter.joints, "baxter.joints",
                    config.limits.head_pan_velocity);
    youbot_arm_ =
        MakeSet("youbot", "youbot_arm",
                {"arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5"},
                youbot.joints, "youbot.joints", arm);
    youbot_gripper_ =
        MakeSet("youbot", "youbot_gripper", {"gripper_finger_joint_l", "gripper_finger_joint_r"},
                youbot.joints, "youbot.joints", kFingerSpeed);
    const double linear = config.limits.base_linear_velocity;
    const std::vector<JointMapping> base = {{youbot.base_x, "base_x", 0},
                                            {youbot.base_y, "base_y", 0},
                                            {youbot.base_theta, "base_theta", 0}};
    base_ = MakeSet("youbot", "youbot_base", {youbot.base_x, youbot.base_y, youbot.base_theta},
                    base, "youbot.base_x", linear);
    const mjModel& model = cell.model();
    const int x = cell.JointId(youbot.base_x), y = cell.JointId(youbot.base_y),
              theta = cell.JointId(youbot.base_theta);
    base_joints_ = {model.jnt_qposadr[x], model.jnt_qposadr[y], model.jnt_qposadr[theta],
                    model.jnt_dofadr[x],  model.jnt_dofadr[y],  model.jnt_dofadr[theta]};
    for (const JointMapping& m : baxter.joints) baxter_state_.push_back(MakeStateJoint(m));
    for (const JointMapping& m : youbot.joints) youbot_state_.push_back(MakeStateJoint(m));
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
    odom_origin_ = {data.qpos[base_joints_.x_qpos], data.qpos[base_joints_.y_qpos],
                    data.qpos[base_joints_.theta_qpos]};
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
      renderer = std::make_unique<twin::OffscreenRenderer>(*context, loop_.cell().model());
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
      ApplyTwist();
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
    for (ServoSet* set : AllSets()) set->servos->StopAll();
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

  // Every mapped twin joint must be a joint of that robot in the cell.
  void CheckMappings(const std::string& robot, const std::vector<JointMapping>& mappings,
                     const std::string& key) const {
    const twin::CellRobot& compiled = cell_.robot(robot);
    for (const JointMapping& m : mappings) {
      const int id = cell_.JointId(m.twin);
      if (id < 0 ||
          std::find(compiled.joints.begin(), compiled.joints.end(), id) == compiled.joints.end()) {
        throw BridgeConfigError(config_.source + ":" + std::to_string(m.line) + ": " + key + "." +
                                m.twin + ": not a joint of the twin's " + robot);
      }
    }
  }

  // The servos of `joints` (twin names) as one commanded set, their robot names from `mappings`.
  ServoSet MakeSet(const std::string& robot, const std::string& name,
                   const std::vector<std::string>& joints,
                   const std::vector<JointMapping>& mappings, const std::string& key,
                   double max_velocity) {
    const twin::CellRobot& compiled = cell_.robot(robot);
    ServoSet set;
    std::vector<std::string> actuators;
    std::vector<double> limits;
    for (const std::string& joint : joints) {
      const auto mapping = std::find_if(mappings.begin(), mappings.end(),
                                        [&](const JointMapping& m) { return m.twin == joint; });
      if (mapping == mappings.end()) {
        throw BridgeConfigError(config_.source + ": " + key + ": expected a mapping for the " +
                                "twin's " + robot + " joint '" + joint + "'");
      }
      const int id = cell_.JointId(joint);
      const auto at = std::find(compiled.joints.begin(), compiled.joints.end(), id);
      if (id < 0 || at == compiled.joints.end()) {
        throw BridgeConfigError(config_.source + ": " + key + ": '" + joint +
                                "' is not a joint of the twin's " + robot);
      }
      const int actuator =
          compiled.actuators[static_cast<std::size_t>(at - compiled.joints.begin())];
      actuators.push_back(mj_id2name(&cell_.model(), mjOBJ_ACTUATOR, actuator));
      limits.push_back(joint == config_.youbot.base_theta ? config_.limits.base_angular_velocity
                                                          : max_velocity);
      set.robot_names.push_back(mapping->robot);
    }
    set.servos = &loop_.controllers().Add(
        std::make_unique<CommandedServos>(name, actuators, limits, config_.command_timeout),
        loop_.model(), *loop_.data());
    return set;
  }

  std::vector<ServoSet*> AllSets() {
    return {&limbs_[0], &limbs_[1],   &grippers_[0],    &grippers_[1],
            &head_,     &youbot_arm_, &youbot_gripper_, &base_};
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
        b.left_joint_command, 10, [this](const JointCommandMsg& m) { OnLimb(limbs_[0], m); }));
    s.push_back(node.Subscribe<JointCommandMsg>(
        b.right_joint_command, 10, [this](const JointCommandMsg& m) { OnLimb(limbs_[1], m); }));
    s.push_back(node.Subscribe<EndEffectorCommandMsg>(
        b.left_gripper_command, 10, [this](const EndEffectorCommandMsg& m) { OnGripper(0, m); }));
    s.push_back(node.Subscribe<EndEffectorCommandMsg>(
        b.right_gripper_command, 10, [this](const EndEffectorCommandMsg& m) { OnGripper(1, m); }));
    s.push_back(node.Subscribe<BoolMsg>(b.enable, 10, [this](const BoolMsg& m) { OnEnable(m); }));
    s.push_back(node.Subscribe<HeadPanCommandMsg>(
        b.head_pan, 10, [this](const HeadPanCommandMsg& m) { OnHeadPan(m); }));
    s.push_back(node.Subscribe<TwistMsg>(y.cmd_vel, 10, [this](const TwistMsg& m) { OnTwist(m); }));
    s.push_back(node.Subscribe<JointVelocitiesMsg>(
        y.arm_velocity_command, 10, [this](const JointVelocitiesMsg& m) {
          OnJointValues(youbot_arm_, m.velocities, config_.youbot.velocity_unit, true);
        }));
    s.push_back(node.Subscribe<JointPositionsMsg>(
        y.arm_position_command, 10, [this](const JointPositionsMsg& m) {
          OnJointValues(youbot_arm_, m.positions, config_.youbot.position_unit, false);
        }));
    s.push_back(node.Subscribe<JointPositionsMsg>(
        y.gripper_position_command, 10, [this](const JointPositionsMsg& m) {
          OnJointValues(youbot_gripper_, m.positions, config_.youbot.gripper_unit, false);
        }));
    return s;
  }

  void Count(bool accepted) { ++(accepted ? stats_.commands_accepted : stats_.commands_rejected); }

  // Baxter JointCommand for one limb: checked whole before any joint is commanded.
  void OnLimb(ServoSet& limb, const JointCommandMsg& m) {
    const bool velocity = m.mode == JointCommandMsg::kVelocityMode;
    const bool position =
        m.mode == JointCommandMsg::kPositionMode || m.mode == JointCommandMsg::kRawPositionMode;
    std::vector<int> index(m.names.size(), -1);
    bool ok = baxter_enabled_ && (velocity || position) && !m.names.empty() &&
              m.names.size() == m.command.size();
    for (std::size_t i = 0; ok && i < m.names.size(); ++i) {
      index[i] = limb.IndexOf(m.names[i]);
      ok = index[i] >= 0 && std::isfinite(m.command[i]);
    }
    Count(ok);
    if (!ok) return;
    const double now = loop_.time();
    for (std::size_t i = 0; i < index.size(); ++i) {
      if (velocity) {
        limb.servos->CommandVelocity(index[i], m.command[i], now);
      } else {
        limb.servos->CommandPosition(index[i], m.command[i], config_.limits.arm_joint_velocity,
                                     now);
      }
    }
  }

  void OnGripper(int side, const EndEffectorCommandMsg& m) {
    ServoSet& gripper = grippers_[static_cast<std::size_t>(side)];
    GripperStatus& status = gripper_status_[static_cast<std::size_t>(side)];
    double open = -1.0;  // fraction of the stroke to go to
    bool ok = baxter_enabled_ && m.id == config_.baxter.gripper_id;
    if (ok && m.command == "go") {
      const nlohmann::json args = nlohmann::json::parse(m.args, nullptr, /*exceptions=*/false);
      ok = args.is_object() && args.contains("position") && args["position"].is_number();
      const double p = ok ? args["position"].get<double>() : -1.0;
      ok = ok && std::isfinite(p) && p >= 0.0 && p <= 100.0;
      open = p / 100.0;
    } else if (ok && m.command == "grip") {
      open = 0.0;
    } else if (ok && m.command == "release") {
      open = 1.0;
    } else if (ok && m.command == "stop") {
      gripper.servos->StopAll();
    } else if (ok && m.command == "calibrate") {
      status.calibrated = 1;
    } else if (ok) {
      ok = m.command == "no_op" || m.command == "prepare_to_grip" ||
           m.command == "clear_calibration";
    }
    Count(ok);
    if (!ok) return;
    if (open >= 0.0) {
      for (int i = 0; i < gripper.servos->size(); ++i) {
        gripper.servos->CommandPosition(i, open * gripper.servos->group().upper(i), kFingerSpeed,
                                        loop_.time());
      }
      status.closing = open < 0.5;
    }
    status.last.command = m.command;
    status.last.command_sender = m.sender;
    status.last.command_sequence = m.sequence;
  }

  // Baxter's /robot/set_super_enable: disabled, its joints stop and hold and its commands are
  // refused (counted) until it is enabled again. Enabled at start, as the twin's robots are.
  void OnEnable(const BoolMsg& m) {
    Count(true);
    baxter_enabled_ = m.data;
    if (!baxter_enabled_) {
      for (ServoSet* set : {&limbs_[0], &limbs_[1], &grippers_[0], &grippers_[1], &head_}) {
        set->servos->StopAll();
      }
    }
  }

  void OnHeadPan(const HeadPanCommandMsg& m) {
    const bool ok = baxter_enabled_ && std::isfinite(m.target) && std::isfinite(m.speed_ratio);
    Count(ok);
    if (!ok) return;
    const double ratio = std::clamp(static_cast<double>(m.speed_ratio), 0.0, 1.0);
    head_.servos->CommandPosition(0, m.target, ratio * config_.limits.head_pan_velocity,
                                  loop_.time());
  }

  void OnTwist(const TwistMsg& m) {
    bool ok = true;
    for (double v : m.linear) ok = ok && std::isfinite(v);
    for (double v : m.angular) ok = ok && std::isfinite(v);
    Count(ok);
    if (!ok) return;
    twist_ = m;
    twist_stamp_ = loop_.time();
  }

  // brics_actuator values: a value whose unit is not the driver's is dropped (counted), as the
  // youBot driver does; an unknown joint or a non-finite value rejects the whole message.
  void OnJointValues(ServoSet& set, const std::vector<JointValueMsg>& values,
                     const std::string& unit, bool velocity) {
    bool ok = !values.empty();
    for (const JointValueMsg& v : values) {
      ok = ok && set.IndexOf(v.joint_uri) >= 0 && std::isfinite(v.value);
    }
    if (!ok) return Count(false);
    const double now = loop_.time();
    for (const JointValueMsg& v : values) {
      if (v.unit != unit) {
        Count(false);
        continue;
      }
      const int i = set.IndexOf(v.joint_uri);
      if (velocity) {
        set.servos->CommandVelocity(i, v.value, now);
      } else {
        set.servos->CommandPosition(
            i, v.value,
            set.servos == youbot_gripper_.servos ? kFingerSpeed : config_.limits.arm_joint_velocity,
            now);
      }
      Count(true);
    }
  }

  // cmd_vel is in the base frame; the twin's planar joints are in the frame the robot was
  // placed in: rotate by the heading, every step, while the command is fresh.
  void ApplyTwist() {
    if (!twist_) return;
    double vx = twist_->linear[0], vy = twist_->linear[1];
    const double speed = std::hypot(vx, vy), limit = config_.limits.base_linear_velocity;
    if (speed > limit) {
      vx *= limit / speed;
      vy *= limit / speed;
    }
    const double theta = loop_.data()->qpos[base_joints_.theta_qpos];
    base_.servos->CommandVelocity(0, std::cos(theta) * vx - std::sin(theta) * vy, twist_stamp_);
    base_.servos->CommandVelocity(1, std::sin(theta) * vx + std::cos(theta) * vy, twist_stamp_);
    base_.servos->CommandVelocity(2, twist_->angular[2], twist_stamp_);
  }

  void PublishStates(double t) {
    baxter_states_.Publish(JointStates(*loop_.data(), baxter_state_, t));
    youbot_states_.Publish(JointStates(*loop_.data(), youbot_state_, t));
    stats_.joint_states_published += 2;
    const mjData& d = *loop_.data();
    for (int side = 0; side < 2; ++side) {
      const ServoSet& g = grippers_[static_cast<std::size_t>(side)];
      const GripperStatus& status = gripper_status_[static_cast<std::size_t>(side)];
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
    odom_.Publish(BaseOdometry(d, base_joints_, odom_origin_, config_.youbot.odom_frame,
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

  // Keeps simulated time at real_time_factor x wall time (sleeps when ahead).
  void Pace(double simulated, std::chrono::steady_clock::time_point wall0) const {
    const double target = simulated / config_.real_time_factor;
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    if (target - wall > 5e-4)
      std::this_thread::sleep_for(std::chrono::duration<double>(target - wall));
  }

  const twin::Cell& cell_;
  const BridgeConfig& config_;
  ServeRosOptions options_;
  twin::PhysicsLoop loop_;
  std::vector<ServoSet> limbs_, grippers_;  // left, right
  ServoSet head_, youbot_arm_, youbot_gripper_, base_;
  std::array<GripperStatus, 2> gripper_status_;
  std::vector<TwinJoint> baxter_state_, youbot_state_;
  PlanarBase base_joints_;
  std::vector<int> mocap_bodies_;
  std::array<double, 3> odom_origin_{};
  bool baxter_enabled_ = true;
  std::optional<TwistMsg> twist_;
  double twist_stamp_ = 0.0;
  Publisher<ClockMsg> clock_;
  Publisher<JointStateMsg> baxter_states_, youbot_states_;
  std::array<Publisher<EndEffectorStateMsg>, 2> gripper_states_;
  Publisher<ImageMsg> image_;
  Publisher<OdometryMsg> odom_;
  Publisher<ImuMsg> imu_;
  std::vector<Publisher<PoseStampedMsg>> poses_;
  ServeRosStats stats_;
};

}  // namespace

ServeRosStats ServeRos(const twin::Cell& cell, const BridgeConfig& config,
                       const ServeRosOptions& options, const std::function<bool()>& stop,
                       ServeRosExtension* extension) {
  Server server(cell, config, options);
  return server.Run(stop, extension);
}

}  // namespace conchrc::bridge
