// Fuzz target: the robots' command messages as `conchrc serve-ros` acts on them in the twin
// (bridge/robot_commands.h): what any ROS node on the network may publish to the twin's Baxter
// and youBot topics. The input is a sequence of messages (fuzz/message_reader.h reads each
// field); after each one the loop steps as serve-ros steps it.
//
// Beyond "no crash, no sanitizer report": whatever arrives, every physics step succeeds (no
// MuJoCo warning: an accepted command never drives the twin unstable), the state stays finite,
// and every message is either accepted or rejected (counted).
// Seeds: fuzz/corpus/robot_commands (each message kind, valid and malformed).
#include <mujoco/mujoco.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/robot_commands.h"
#include "fuzz/bridge_fixture.h"
#include "fuzz/message_reader.h"
#include "twin/cell.h"
#include "twin/physics_loop.h"

namespace {

using conchrc::fuzz::MessageReader;
namespace bridge = conchrc::bridge;

using conchrc::fuzz::Require;

// The shared fixture, with units in the vocabulary and the gripper's commands.
struct Fixture : conchrc::fuzz::BridgeFixture {
  Fixture() {
    names.insert(names.end(),
                 {"s^-1 rad", "m", "rad", config.youbot.velocity_unit, config.youbot.gripper_unit});
  }
  const std::vector<std::string> commands = {"go",
                                             "grip",
                                             "release",
                                             "stop",
                                             "calibrate",
                                             "no_op",
                                             "prepare_to_grip",
                                             "bogus",
                                             "clear_calibration"};
};

std::string GripperArgs(MessageReader& in) {
  switch (in.Count(5)) {
    case 0: {
      char args[64];
      std::snprintf(args, sizeof args, "{\"position\": %.17g}", in.Number());
      return args;
    }
    case 1:
      return "{\"position\": \"50\"}";
    case 2:
      return "{\"position\": 1e999}";
    case 3:
      return "[50]";
    default:
      return in.Name({"", "{", "{\"position\": 50", "null"});
  }
}

std::vector<bridge::JointValueMsg> JointValues(MessageReader& in, const Fixture& f) {
  std::vector<bridge::JointValueMsg> values(static_cast<std::size_t>(in.Count(7)));
  for (bridge::JointValueMsg& value : values) {
    value.time_stamp = in.Number();
    value.joint_uri = in.Name(f.names);
    value.unit = in.Name(f.names);
    value.value = in.Number();
  }
  return values;
}

// One message from the input to `commands`; returns how many accept/reject counts it may add.
long long Deliver(MessageReader& in, const Fixture& f, bridge::RobotCommands* commands) {
  const int kind = in.Count(8);
  switch (kind) {
    case 0:
    case 1: {
      bridge::JointCommandMsg m;
      m.mode = static_cast<std::int32_t>(in.Count(5));
      const int n = in.Count(9);
      for (int i = 0; i < n; ++i) m.names.push_back(in.Name(f.names));
      m.command = in.Numbers(9);
      commands->OnLimb(kind, m);
      return 1;
    }
    case 2:
    case 3: {
      bridge::EndEffectorCommandMsg m;
      m.id = in.Count(3) == 0 ? 1u : f.config.baxter.gripper_id;
      m.command = in.Name(f.commands);
      m.args = GripperArgs(in);
      m.sender = in.Name({"conchrc_bridge"});
      m.sequence = in.Byte();
      commands->OnGripper(kind - 2, m);
      return 1;
    }
    case 4:
      commands->OnEnable({in.Byte() % 2 == 1});
      return 1;
    case 5: {
      bridge::HeadPanCommandMsg m;
      m.target = static_cast<float>(in.Number());
      m.speed_ratio = static_cast<float>(in.Number());
      m.enable_pan_request = in.Byte();
      commands->OnHeadPan(m);
      return 1;
    }
    case 6: {
      bridge::TwistMsg m;
      for (double& v : m.linear) v = in.Number();
      for (double& v : m.angular) v = in.Number();
      commands->OnTwist(m);
      return 1;
    }
    case 7: {
      bridge::JointVelocitiesMsg m;
      m.velocities = JointValues(in, f);
      commands->OnArmVelocities(m);
      return static_cast<long long>(m.velocities.size()) + 1;
    }
    default: {
      bridge::JointPositionsMsg m;
      m.positions = JointValues(in, f);
      if (in.Byte() % 2 == 0) {
        commands->OnArmPositions(m);
      } else {
        commands->OnGripperPositions(m);
      }
      return static_cast<long long>(m.positions.size()) + 1;
    }
  }
}

bool Finite(const double* values, int n) {
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(values[i])) return false;
  }
  return true;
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
  conchrc::twin::PhysicsLoop loop(f.cell, 1.0 / f.config.control_rate);
  bridge::RobotCommands commands(f.cell, f.config, loop);
  MessageReader in(data, size);
  const mjModel& model = loop.model();
  // at most 64 messages, each followed by 1 .. 16 steps (2 .. 32 ms): a short input, a short run
  for (int message = 0; message < 64 && !in.empty(); ++message) {
    const long long before = commands.accepted() + commands.rejected();
    const long long most = Deliver(in, f, &commands);
    const long long counted = commands.accepted() + commands.rejected() - before;
    Require(counted >= 1 && counted <= most);
    const int steps = 1 + in.Count(15);
    for (int s = 0; s < steps; ++s) {
      commands.ApplyTwist();
      Require(loop.Step());
      Require(Finite(loop.data()->qpos, model.nq) && Finite(loop.data()->qvel, model.nv));
    }
  }
  commands.StopAll();
  return 0;
}
