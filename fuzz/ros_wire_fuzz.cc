// Fuzz target: the robots' state messages as bytes on the wire, decoded as `conchrc bridge`'s
// subscriptions decode them (bridge::DecodeRosMessage: roscpp's ros::serialization into
// sensor_msgs/JointState, nav_msgs/Odometry or geometry_msgs/PoseStamped, then the field list onto
// the plain message) and handed to the bridge's intake (bridge/state_intake.h), as
// bridge/ros_hardware.cc's callbacks do. fuzz/robot_states_fuzz.cc reaches the intake with any
// well-formed message; this one reaches what comes before it: the length prefixes, strings and
// arrays of a malformed frame, through the header-only deserialisers compiled with ASan + UBSan
// here.
//
// Input: byte 0 picks the topic (modulo 4: Baxter's joint_states, the youBot's joint_states, the
// youBot's odom, a tracked body's pose; for a pose, byte 0 / 4 picks the body), the rest is the
// message's serialised body (the TCPROS frame without its 4-byte length). Beyond "no crash, no
// sanitizer report": a message that decodes is accepted or counted as rejected, never dropped
// silently.
// Seeds: fuzz/corpus/ros_wire (each topic's message as serve-ros publishes it, and truncated).
#include <mujoco/mujoco.h>

#include <cstddef>
#include <cstdint>
#include <memory>

#include "bridge/bridge_config.h"
#include "bridge/ros_node.h"
#include "bridge/state_intake.h"
#include "control/hardware_interface.h"
#include "control/mirror_hardware.h"
#include "fuzz/bridge_fixture.h"
#include "twin/cell.h"
#include "twin/mujoco_handles.h"

namespace {

namespace bridge = conchrc::bridge;
namespace control = conchrc::control;
using conchrc::fuzz::Require;
using Fixture = conchrc::fuzz::BridgeFixture;

long long Counted(const bridge::StateIntake& intake) {
  const bridge::StateIntakeCounts& c = intake.counts();
  return c.joint_states + c.odometry + c.poses + intake.rejected_total();
}

}  // namespace

// The cell is built before the first input, so that it does not count against its -timeout.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static_cast<void>(conchrc::fuzz::SharedFixture<Fixture>());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const Fixture& f = conchrc::fuzz::SharedFixture<Fixture>();
  const mjModel& model = f.cell.model();
  conchrc::twin::MjDataPtr state = conchrc::twin::MakeData(model, f.cell.home_key());
  mj_forward(&model, state.get());
  conchrc::fuzz::DiscardingCommandSink robots;
  control::MirrorHardware mirror(
      model, *state, bridge::MirrorConfigFromBridge(f.config, f.cell.controller_names(), model),
      &robots);
  bridge::StateIntake intake(f.config, &mirror, model, *state);
  intake.SetTime(0.0);  // the seeds' stamps are 0: fresh

  const std::uint8_t topic = data[0];
  const std::uint8_t* body = data + 1;
  const std::size_t length = size - 1;
  bool delivered = false;
  switch (topic % 4) {
    case 0:
    case 1: {
      bridge::JointStateMsg m;
      delivered = bridge::DecodeRosMessage(body, length, &m);
      if (delivered) {
        intake.OnJointState(
            topic % 4 == 0 ? bridge::StateSource::kBaxter : bridge::StateSource::kYoubot, m);
      }
      break;
    }
    case 2: {
      bridge::OdometryMsg m;
      delivered = bridge::DecodeRosMessage(body, length, &m);
      if (delivered) intake.OnOdometry(m);
      break;
    }
    default: {
      const int bodies = static_cast<int>(mirror.config().tracked_bodies.size());
      bridge::PoseStampedMsg m;
      delivered = bodies > 0 && bridge::DecodeRosMessage(body, length, &m);
      if (delivered) intake.OnPose(topic / 4 % bodies, m);
      break;
    }
  }
  Require(Counted(intake) == (delivered ? 1 : 0));
  return 0;
}
