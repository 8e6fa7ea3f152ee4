// Fuzz target: the real robots' state messages as `conchrc bridge` takes them in
// (bridge/state_intake.h: Baxter's and the youBot's JointState, the youBot's Odometry, the
// motion-capture poses) and mirrors them into the twin that commands the robots
// (control/mirror_hardware.h), one control cycle after each message, with the execution
// manager moving the youBot's base to the operator and Baxter's left arm to the hand-over. The
// input is a sequence of messages (fuzz/message_reader.h reads each field) and the clock's advance
// before each.
//
// Beyond "no crash, no sanitizer report": whatever the robots report, every command frame the
// bridge would send is finite and inside the paper's limits (each arm joint at most the arm speed
// limit, the base's planar speed and yaw rate at most theirs), and every message is accepted or
// counted as rejected.
// Seeds: fuzz/corpus/robot_states (each message kind, valid and malformed).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/state_intake.h"
#include "control/execution_manager.h"
#include "control/hardware_interface.h"
#include "control/knowledge.h"
#include "control/mirror_hardware.h"
#include "fuzz/bridge_fixture.h"
#include "fuzz/message_reader.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"

namespace {

using conchrc::fuzz::MessageReader;
namespace bridge = conchrc::bridge;
namespace control = conchrc::control;

using conchrc::fuzz::Require;
using Fixture = conchrc::fuzz::BridgeFixture;

// The bridge's loop (app/bridge_backend.cc, tests/bridge/ros_hardware_test.cc's rig) without ROS.
struct Bridge {
  explicit Bridge(const Fixture& f)
      : model(mj_copyModel(nullptr, &f.cell.model())),
        data(conchrc::twin::MakeData(*model, f.cell.home_key())),
        controllers(*model, 1.0 / f.config.control_rate),
        random(3) {
    mj_forward(model.get(), data.get());
    control::ExecutionConfig execution;
    execution.names = f.cell.controller_names();
    manager = std::make_unique<control::ExecutionManager>(std::move(execution), model.get(), *data,
                                                          &controllers, &random);
    manager->knowledge() = control::DefaultKnowledge(*model, *data, f.cell.places().robots);
    mirror = std::make_unique<control::MirrorHardware>(
        *model, *data, bridge::MirrorConfigFromBridge(f.config, f.cell.controller_names(), *model),
        &robots);
    intake = std::make_unique<bridge::StateIntake>(f.config, mirror.get(), *model, *data);
    cycle = std::make_unique<control::ControlCycle>(*model, &controllers, mirror.get());
    // robots in motion, so that the frames carry commands for the limits to hold
    Require(manager
                ->Start(control::Agent::kYoubotBase,
                        {control::ActionKind::kMoveTo, control::Target::kOperator}, 0.0)
                .accepted);
    Require(manager
                ->Start(control::Agent::kBaxterLeft,
                        {control::ActionKind::kApproach, control::Target::kHandover}, 0.0)
                .accepted);
  }
  conchrc::twin::MjModelPtr model;
  conchrc::twin::MjDataPtr data;
  control::ControllerManager controllers;
  std::mt19937_64 random;
  std::unique_ptr<control::ExecutionManager> manager;
  conchrc::fuzz::DiscardingCommandSink robots;
  std::unique_ptr<control::MirrorHardware> mirror;
  std::unique_ptr<bridge::StateIntake> intake;
  std::unique_ptr<control::ControlCycle> cycle;
};

// A stamp near the clock (most messages fresh), or any number.
double Stamp(MessageReader& in, double now) {
  return in.Byte() % 4 == 0 ? in.Number() : now + in.Number() / 64.0;
}

long long Counted(const bridge::StateIntake& intake) {
  const bridge::StateIntakeCounts& c = intake.counts();
  return c.joint_states + c.odometry + c.poses + intake.rejected_total();
}

// Returns whether a message was delivered.
bool Deliver(MessageReader& in, const Fixture& f, double now, Bridge* b) {
  const int kind = in.Count(3);
  if (kind <= 1) {
    bridge::JointStateMsg m;
    m.header.stamp = Stamp(in, now);
    const int n = in.Count(24);
    for (int i = 0; i < n; ++i) m.name.push_back(in.Name(f.names));
    m.position = in.Numbers(24);
    m.velocity = in.Numbers(24);
    m.effort = in.Numbers(24);
    b->intake->OnJointState(kind == 0 ? bridge::StateSource::kBaxter : bridge::StateSource::kYoubot,
                            m);
    return true;
  }
  if (kind == 2) {
    bridge::OdometryMsg m;
    m.header.stamp = Stamp(in, now);
    for (double& v : m.pose.position) v = in.Number();
    for (double& v : m.pose.orientation) v = in.Number();
    for (double& v : m.twist.linear) v = in.Number();
    for (double& v : m.twist.angular) v = in.Number();
    b->intake->OnOdometry(m);
    return true;
  }
  const int bodies = static_cast<int>(b->mirror->config().tracked_bodies.size());
  if (bodies == 0) return false;
  {
    bridge::PoseStampedMsg m;
    m.header.stamp = Stamp(in, now);
    for (double& v : m.pose.position) v = in.Number();
    for (double& v : m.pose.orientation) v = in.Number();
    b->intake->OnPose(in.Byte() % bodies, m);
  }
  return true;
}

// The frame keeps the limits whatever came in.
void RequireSafe(const control::CommandFrame& frame, const control::CommandLimits& limits) {
  constexpr double kSlack = 1e-9;
  for (const control::GroupCommand& group : frame.groups) {
    if (!group.send) continue;
    for (int i = 0; i < group.size; ++i) Require(std::isfinite(group.values[i]));
    if (group.kind == control::CommandKind::kGripperPosition) continue;
    if (group.kind == control::CommandKind::kJointVelocity) {
      for (int i = 0; i < group.size; ++i) {
        Require(std::abs(group.values[i]) <= limits.arm_joint_speed + kSlack);
      }
    } else {
      Require(std::hypot(group.values[0], group.values[1]) <= limits.base_linear_speed + kSlack);
      Require(std::abs(group.values[2]) <= limits.base_angular_speed + kSlack);
    }
    // a stop holds every robot: no velocity at all
    for (int i = 0; frame.stop && i < group.size; ++i) Require(group.values[i] == 0.0);
  }
}

}  // namespace

// The cell is built before the first input (several seconds under ASan on a loaded machine),
// so that it does not count against the first input's -timeout.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static_cast<void>(conchrc::fuzz::SharedFixture<Fixture>());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const Fixture& f = conchrc::fuzz::SharedFixture<Fixture>();
  Bridge b(f);
  MessageReader in(data, size);
  const double period = 1.0 / f.config.control_rate;
  double now = 0.0;
  // at most 64 messages, each followed by one control cycle 0 .. 15 periods later
  for (int message = 0; message < 64 && !in.empty(); ++message) {
    const long long before = Counted(*b.intake);
    const bool delivered = Deliver(in, f, now, &b);
    Require(Counted(*b.intake) == before + (delivered ? 1 : 0));
    now += period * in.Count(15);
    b.intake->SetTime(now);
    b.mirror->SetTime(now);
    static_cast<void>(b.cycle->Run(*b.model, b.data.get()));
    RequireSafe(b.mirror->last_frame(), b.mirror->config().limits);
  }
  return 0;
}
