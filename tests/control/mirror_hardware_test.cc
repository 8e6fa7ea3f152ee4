// The real robots' side of the seam (control/mirror_hardware.h), driven by the unchanged
// execution manager. The robot at the other end is a velocity-mode robot integrated
// kinematically (what a real robot's joint velocity interface does, without its dynamics): it
// follows the frames the mirror sends and reports its joint states and odometry back, stamped.
// It can act on each frame some periods late (the command's hop to a robot and the age of its
// state messages: serve-ros over ROS is 2-3 periods behind).
#include "control/mirror_hardware.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <optional>
#include <random>
#include <vector>

#include "control/execution_manager.h"
#include "control/hardware_interface.h"
#include "control/knowledge.h"
#include "tests/control/cell_fixture.h"
#include "twin/mujoco_handles.h"

namespace conchrc::control {
namespace {

constexpr double kPeriod = 0.01;

class KinematicRobot final : public CommandSink {
 public:
  void Attach(const mjModel& model, const mjData& home, MirrorHardware* mirror) {
    mirror_ = mirror;
    const MirrorConfig& config = mirror->config();
    for (const CommandGroupConfig& group : config.groups) {
      Group g;
      g.kind = group.kind;
      for (const std::string& actuator : group.actuators) {
        const int a = mj_name2id(&model, mjOBJ_ACTUATOR, actuator.c_str());
        const int joint = model.actuator_trnid[2 * a];
        g.index.push_back(mirror->joint_index(mj_id2name(&model, mjOBJ_JOINT, joint)));
        g.q.push_back(home.qpos[model.jnt_qposadr[joint]]);
      }
      g.v.assign(g.q.size(), 0.0);
      groups_.push_back(g);
    }
    const int body = mj_name2id(&model, mjOBJ_BODY, config.base_body.c_str());
    for (Group& g : groups_) {
      if (g.kind != CommandKind::kBaseVelocity) continue;
      // the odometry's world pose = the base body's (joint coordinates plus the origin)
      origin_[0] = home.xpos[3 * body] - g.q[0];
      origin_[1] = home.xpos[3 * body + 1] - g.q[1];
      origin_[2] = std::atan2(home.xmat[9 * body + 3], home.xmat[9 * body]) - g.q[2];
    }
  }

  void Send(const CommandFrame& frame) override {
    if (latency == 0) return Apply(frame);
    in_flight_.push_back({frame.stop, {frame.groups.begin(), frame.groups.end()}});
    if (static_cast<int>(in_flight_.size()) <= latency) return;
    const Late late = std::move(in_flight_.front());
    in_flight_.pop_front();
    CommandFrame acted{frame.time, late.stop, late.groups};
    Apply(acted);
  }

  void Apply(const CommandFrame& frame) {
    ++frames;
    last_stop = frame.stop;
    for (size_t k = 0; k < frame.groups.size(); ++k) {
      const GroupCommand& c = frame.groups[k];
      Group& g = groups_[k];
      if (!c.send) continue;
      for (int i = 0; i < c.size; ++i) {
        g.v[static_cast<size_t>(i)] = c.values[static_cast<size_t>(i)];
        if (c.kind == CommandKind::kJointVelocity) {
          max_joint_speed = std::max(max_joint_speed, std::abs(c.values[static_cast<size_t>(i)]));
        }
      }
      if (c.kind == CommandKind::kBaseVelocity) {
        max_base_linear = std::max(max_base_linear, std::hypot(c.values[0], c.values[1]));
        max_base_angular = std::max(max_base_angular, std::abs(c.values[2]));
      }
      if (frame.stop && c.kind != CommandKind::kGripperPosition) {
        for (int i = 0; i < c.size; ++i)
          all_zero = all_zero && c.values[static_cast<size_t>(i)] == 0;
      }
    }
  }

  // One period under the last frame.
  void Advance(double dt) {
    for (Group& g : groups_) {
      switch (g.kind) {
        case CommandKind::kJointVelocity:
          for (size_t i = 0; i < g.q.size(); ++i) {
            if (static_cast<int>(i) != stuck_joint || &g != stuck_group_) g.q[i] += g.v[i] * dt;
          }
          break;
        case CommandKind::kBaseVelocity: {
          const double yaw = origin_[2] + g.q[2];
          g.q[0] += (std::cos(yaw) * g.v[0] - std::sin(yaw) * g.v[1]) * dt;
          g.q[1] += (std::sin(yaw) * g.v[0] + std::cos(yaw) * g.v[1]) * dt;
          g.q[2] += g.v[2] * dt;
          break;
        }
        case CommandKind::kGripperPosition:
          for (size_t i = 0; i < g.q.size(); ++i) {
            g.q[i] += std::clamp(g.v[i] - g.q[i], -0.05 * dt, 0.05 * dt);
          }
          break;
      }
    }
  }

  // The robot's state messages at `t`.
  void Report(double t) {
    for (Group& g : groups_) {
      if (g.kind == CommandKind::kBaseVelocity) {
        const double yaw = origin_[2] + g.q[2];
        mirror_->SetBasePose(origin_[0] + g.q[0], origin_[1] + g.q[1], yaw, g.v[0], g.v[1], g.v[2],
                             t);
        continue;
      }
      for (size_t i = 0; i < g.q.size(); ++i) {
        const double v = g.kind == CommandKind::kJointVelocity ? g.v[i] : 0.0;
        mirror_->SetJoint(g.index[i], g.q[i], v, t);
      }
    }
  }

  // One joint of group `group` ignores its commands from now on (a broken joint).
  void Stick(int group, int joint) {
    stuck_group_ = &groups_[static_cast<size_t>(group)];
    stuck_joint = joint;
  }
  double base_x() const { return groups_.back().q[0] + origin_[0]; }
  double base_y() const { return groups_.back().q[1] + origin_[1]; }

  long long frames = 0;
  bool last_stop = false;
  bool all_zero = true;  // every velocity of every stop frame was zero
  double max_joint_speed = 0.0, max_base_linear = 0.0, max_base_angular = 0.0;
  int stuck_joint = -1;
  int latency = 0;  // frames sent and not yet acted on

 private:
  struct Late {
    bool stop = false;
    std::vector<GroupCommand> groups;
  };
  std::deque<Late> in_flight_;
  struct Group {
    CommandKind kind;
    std::vector<int> index;
    std::vector<double> q, v;
  };
  MirrorHardware* mirror_ = nullptr;
  std::vector<Group> groups_;
  const Group* stuck_group_ = nullptr;
  double origin_[3] = {0, 0, 0};
};

// The twin's model and a mirror mjData with the unchanged execution manager's controllers,
// over the mirror, over the kinematic robot.
struct MirrorRig {
  explicit MirrorRig(const twin::Cell& cell)
      : MirrorRig(cell, MirrorConfigFor(cell.controller_names())) {}
  MirrorRig(const twin::Cell& cell, MirrorConfig config)
      : model(mj_copyModel(nullptr, &cell.model())),
        data(twin::MakeData(*model, cell.home_key())),
        controllers(*model, kPeriod),
        random(7) {
    mj_forward(model.get(), data.get());
    ExecutionConfig execution;
    execution.names = cell.controller_names();
    manager = std::make_unique<ExecutionManager>(std::move(execution), model.get(), *data,
                                                 &controllers, &random);
    manager->knowledge() = DefaultKnowledge(*model, *data, cell.places().robots);
    mirror = std::make_unique<MirrorHardware>(*model, *data, std::move(config), &robot);
    robot.Attach(*model, *data, mirror.get());
    cycle = std::make_unique<ControlCycle>(*model, &controllers, mirror.get());
  }

  // One cycle: the robot reports (unless `silent`), the cycle runs, the robot moves for
  // `cycle` periods (a loop that falls behind) before the next.
  void Period(bool silent = false) {
    if (!silent) robot.Report(t);
    mirror->SetTime(t);
    ASSERT_TRUE(cycle->Run(*model, data.get()));
    robot.Advance(cycle_periods * kPeriod);
    t += cycle_periods * kPeriod;
  }

  // Periods until `agent`'s acknowledgement (every acknowledgement is kept in acks).
  std::optional<Acknowledgement> Await(Agent agent, double timeout) {
    const double end = t + timeout;
    while (true) {
      for (const Acknowledgement& ack : acks) {
        if (ack.agent == agent) return ack;
      }
      if (t >= end) return std::nullopt;
      Period();
      Acknowledgement ack;
      while (manager->PollAcknowledgement(&ack)) acks.push_back(ack);
    }
  }

  twin::MjModelPtr model;
  twin::MjDataPtr data;
  ControllerManager controllers;
  std::mt19937_64 random;
  std::unique_ptr<ExecutionManager> manager;
  KinematicRobot robot;
  std::unique_ptr<MirrorHardware> mirror;
  std::unique_ptr<ControlCycle> cycle;
  double t = 0.0;
  int cycle_periods = 1;
  std::vector<Acknowledgement> acks;
};

TEST(MirrorHardwareTest, TheExecutionManagerDrivesTheBaseAndAnArmOverTheMirrorWithinTheLimits) {
  MirrorRig rig(testing::SharedCell(0.02));
  // the youBot's home is its carry configuration: a hand-over pose 0.8 rad round arm_joint_1
  rig.manager->knowledge().youbot_handover_joints[0] -= 0.8;
  ASSERT_TRUE(
      rig.manager->Start(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator}, rig.t));
  ASSERT_TRUE(
      rig.manager->Start(Agent::kYoubotArm, {ActionKind::kApproach, Target::kOperator}, rig.t));
  const std::optional<Acknowledgement> arm = rig.Await(Agent::kYoubotArm, 30.0);
  ASSERT_TRUE(arm.has_value());
  EXPECT_EQ(arm->result, ActionResult::kDone) << ToString(arm->reason);
  const std::optional<Acknowledgement> base = rig.Await(Agent::kYoubotBase, 60.0);
  ASSERT_TRUE(base.has_value());
  EXPECT_EQ(base->result, ActionResult::kDone) << ToString(base->reason);
  // the robot (not only the mirror) is where the knowledge puts the hand-over spot
  const PlanarPose spot = rig.manager->knowledge().youbot_handover_spot;
  EXPECT_NEAR(rig.robot.base_x(), spot.x, 0.01);
  EXPECT_NEAR(rig.robot.base_y(), spot.y, 0.01);
  // one frame per period, every command within the paper's limits
  EXPECT_GE(rig.robot.frames, static_cast<long long>(rig.t / kPeriod) - 1);
  EXPECT_LE(rig.robot.max_joint_speed, kArmJointSpeedLimit);
  EXPECT_LE(rig.robot.max_base_linear, kBaseLinearSpeedLimit);
  EXPECT_LE(rig.robot.max_base_angular, kBaseAngularSpeedLimit);
  // it did move: a quarter turn at the yaw limit bounds this move, not the planar speed
  EXPECT_GT(rig.robot.max_base_angular, 0.25);
  EXPECT_GT(rig.robot.max_base_linear, 0.1);
  EXPECT_EQ(rig.mirror->watchdog().trips(), 0);
  EXPECT_EQ(rig.mirror->divergence().diverged_count(), 0);
  // a robot that acts at once has no frames in flight
  EXPECT_EQ(rig.mirror->frames_in_flight(rig.mirror->group_index("youbot_arm")), 0);
  EXPECT_EQ(rig.mirror->frames_in_flight(rig.mirror->group_index("youbot_base")), 0);
}

// The robots' motions over the mirror take the twin's time although the robot acts on every
// command two periods late and, in the second case, the cycles come every two periods. Over
// serve-ros they took 1.7-2.8 times the twin's: the speed governor braked on the same stale
// measurement at each of a period's substeps (with latency, ringing between 0 and 0.6 rad/s),
// and the references were integrated over the nominal period whatever the cycles' own
// (docs/bridge.md, "Motion durations over ROS"). Then the short youBot arm turn still took
// 0.33-0.40 s more: the position correction held the measured joints, not the joints as the
// frames in flight leave them, to the reference at the period's end, so at every stop the
// robot overshot by about its latency and a period of motion (8.9 mrad), which the 5/s gain
// took back. With the frames in flight predicted each motion takes the twin's time plus about
// the latency and a period or two.
TEST(MirrorHardwareTest, MotionsOverTheMirrorTakeTheTwinsTimeDespiteLatencyAndLateCycles) {
  const twin::Cell& cell = testing::SharedCell(0.02);
  struct Motion {
    Agent agent;
    ActionRequest request;
    const char* group;
  };
  const Motion motions[] = {
      {Agent::kBaxterRight, {ActionKind::kApproach, Target::kInspection}, "baxter_right_arm"},
      {Agent::kYoubotArm, {ActionKind::kApproach, Target::kOperator}, "youbot_arm"},
      {Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator}, "youbot_base"}};
  for (const Motion& motion : motions) {
    SCOPED_TRACE(std::string(ToString(motion.agent)));
    testing::Twin twin(cell);
    // the youBot's home is its carry configuration: a hand-over pose 0.8 rad round arm_joint_1
    twin.manager->knowledge().youbot_handover_joints[0] -= 0.8;
    const std::optional<Acknowledgement> in_twin = twin.Run(motion.agent, motion.request, 30.0);
    ASSERT_TRUE(in_twin.has_value());
    ASSERT_EQ(in_twin->result, ActionResult::kDone);
    const double twin_time = twin.loop.time();
    for (const int cycle_periods : {1, 2}) {
      SCOPED_TRACE(cycle_periods);
      MirrorRig rig(cell);
      rig.robot.latency = 2 / cycle_periods;  // 20 ms either way
      rig.cycle_periods = cycle_periods;
      rig.manager->knowledge().youbot_handover_joints[0] -= 0.8;
      ASSERT_TRUE(rig.manager->Start(motion.agent, motion.request, rig.t));
      const std::optional<Acknowledgement> over = rig.Await(motion.agent, 30.0);
      ASSERT_TRUE(over.has_value());
      EXPECT_EQ(over->result, ActionResult::kDone) << ToString(over->reason);
      // Done within the twin's time plus the latency and 13 periods (2.0-2.8 times it before
      // the period fixes; the youBot arm's 1.56 s turn 1.89-1.96 s before the frames in
      // flight, 1.61-1.64 s with them).
      std::printf("%s every %d periods: %.2f s, the twin %.2f s\n",
                  std::string(ToString(motion.agent)).c_str(), cycle_periods, rig.t, twin_time);
      EXPECT_LE(rig.t, twin_time + 0.02 + 13 * kPeriod);
      // the mirror found the robot's latency: the frames sent and not yet carried out
      EXPECT_EQ(rig.mirror->frames_in_flight(rig.mirror->group_index(motion.group)),
                rig.robot.latency);
      EXPECT_GE(rig.t, 0.9 * twin_time);  // and not by going faster than the twin
      EXPECT_LE(rig.robot.max_joint_speed, kArmJointSpeedLimit);
      EXPECT_LE(rig.robot.max_base_linear, kBaseLinearSpeedLimit);
      EXPECT_LE(rig.robot.max_base_angular, kBaseAngularSpeedLimit);
      EXPECT_EQ(rig.mirror->watchdog().trips(), 0);
    }
  }
}

TEST(MirrorHardwareTest, StatesThatStopArrivingStopTheRobotsUntilFreshAndConfirmed) {
  MirrorRig rig(testing::SharedCell(0.02));
  ASSERT_TRUE(
      rig.manager->Start(Agent::kYoubotBase, {ActionKind::kMoveTo, Target::kOperator}, rig.t));
  for (int i = 0; i < 300; ++i) rig.Period();  // 3 s: cruising
  ASSERT_FALSE(rig.robot.last_stop);
  // the robot side goes silent: within the watchdog's age (0.1 s) and one period, stop frames
  const double silent_from = rig.t;
  while (!rig.robot.last_stop) {
    rig.Period(/*silent=*/true);
    ASSERT_LE(rig.t - silent_from, 0.1 + 2 * kPeriod);
  }
  EXPECT_EQ(rig.mirror->watchdog().state(), WatchdogState::kTripped);
  EXPECT_TRUE(rig.manager->busy(Agent::kYoubotBase));  // paused, not failed
  for (int i = 0; i < 50; ++i) rig.Period(true);
  EXPECT_TRUE(rig.robot.last_stop);
  // states again: still stopped until the operator confirms
  for (int i = 0; i < 50; ++i) rig.Period();
  EXPECT_EQ(rig.mirror->watchdog().state(), WatchdogState::kAwaitingConfirm);
  EXPECT_TRUE(rig.robot.last_stop);
  EXPECT_TRUE(rig.robot.all_zero);
  ASSERT_TRUE(rig.mirror->Confirm());
  const std::optional<Acknowledgement> base = rig.Await(Agent::kYoubotBase, 60.0);
  ASSERT_TRUE(base.has_value());
  EXPECT_EQ(base->result, ActionResult::kDone) << ToString(base->reason);
  EXPECT_EQ(rig.mirror->watchdog().trips(), 1);
  EXPECT_LE(rig.robot.max_base_linear, kBaseLinearSpeedLimit);
}

TEST(MirrorHardwareTest, AJointThatDoesNotFollowIsReportedAsDiverged) {
  MirrorRig rig(testing::SharedCell(0.02));
  const int youbot_arm = rig.mirror->group_index("youbot_arm");
  ASSERT_GE(youbot_arm, 0);
  // a hand-over configuration 0.8 rad round arm_joint_1 from the home (= carry) pose, and
  // arm_joint_1 stays where it is
  rig.manager->knowledge().youbot_handover_joints[0] -= 0.8;
  const int farthest = 0;
  rig.robot.Stick(youbot_arm, farthest);
  ASSERT_TRUE(
      rig.manager->Start(Agent::kYoubotArm, {ActionKind::kApproach, Target::kOperator}, rig.t));
  std::optional<DivergenceEvent> event;
  for (int i = 0; i < 1000 && !event; ++i) {
    rig.Period();
    event = rig.mirror->divergence().Poll();
  }
  ASSERT_TRUE(event.has_value());
  EXPECT_TRUE(event->started);
  EXPECT_EQ(rig.mirror->divergence().name(event->joint),
            "arm_joint_" + std::to_string(farthest + 1));
  EXPECT_GT(event->error, 0.05);
  EXPECT_GE(event->time - event->since, 0.5);
  EXPECT_EQ(rig.mirror->divergence().diverged_count(), 1);
}

TEST(MirrorHardwareTest, NamesThatDoNotFitTheModelAreRefused) {
  const twin::Cell& cell = testing::SharedCell(0.02);
  twin::MjDataPtr data = twin::MakeData(cell.model(), cell.home_key());
  mj_forward(&cell.model(), data.get());
  KinematicRobot robot;
  MirrorConfig config = MirrorConfigFor(cell.controller_names());
  config.groups[0].actuators.push_back("no_such_actuator");
  EXPECT_THROW(MirrorHardware(cell.model(), *data, config, &robot), ControllerConfigError);
  config = MirrorConfigFor(cell.controller_names());
  config.tracked_bodies = {"table"};  // not a free body
  EXPECT_THROW(MirrorHardware(cell.model(), *data, config, &robot), ControllerConfigError);
  config = MirrorConfigFor(cell.controller_names());
  config.groups.push_back(config.groups[0]);  // every joint measured twice
  EXPECT_THROW(MirrorHardware(cell.model(), *data, config, &robot), ControllerConfigError);
  config = MirrorConfigFor(cell.controller_names());
  config.position_gain = std::nan("");
  EXPECT_THROW(MirrorHardware(cell.model(), *data, config, &robot), ControllerConfigError);
}

TEST(MirrorHardwareTest, TrackedBodiesAndMeasuredJointsAreWrittenIntoTheMirror) {
  const twin::Cell& cell = testing::SharedCell(0.02);
  MirrorConfig config = MirrorConfigFor(cell.controller_names());
  config.tracked_bodies = {cell.objects()[0].name};
  MirrorRig rig(cell, config);
  const Eigen::Vector3d where(1.1, -0.3, 0.8);
  rig.mirror->SetBodyPose(
      0, where, Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ())), 0.0);
  const int joint = rig.mirror->joint_index("left_s0");
  ASSERT_GE(joint, 0);
  rig.Period();
  rig.mirror->SetJoint(joint, 0.123, 0.0, rig.t);
  rig.Period(/*silent=*/true);
  const int body = cell.objects()[0].body;
  EXPECT_NEAR(rig.data->xpos[3 * body], where.x(), 1e-12);
  EXPECT_NEAR(rig.data->xpos[3 * body + 2], where.z(), 1e-12);
  EXPECT_NEAR(std::atan2(rig.data->xmat[9 * body + 3], rig.data->xmat[9 * body]), 0.3, 1e-9);
  const int id = mj_name2id(rig.model.get(), mjOBJ_JOINT, "left_s0");
  EXPECT_EQ(rig.data->qpos[rig.model->jnt_qposadr[id]], 0.123);
}

}  // namespace
}  // namespace conchrc::control
