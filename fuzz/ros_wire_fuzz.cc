// Fuzz target: the messages the bridge and serve-ros receive, as bytes on the wire, decoded as
// their subscriptions decode them (bridge::DecodeWire, bridge/ros_wire.h: every length prefix
// checked against the bytes left before anything is allocated, trailing bytes an error) and, for
// the robots' state messages, handed to the bridge's intake (bridge/state_intake.h), as
// bridge/ros_hardware.cc's callbacks do. fuzz/robot_states_fuzz.cc reaches the intake with any
// well-formed message; this one reaches what comes before it: the length prefixes, strings and
// arrays of a malformed frame.
//
// Input: byte 0 picks the topic, the rest is the message's serialised body (the TCPROS frame
// without its 4-byte length). Byte 0 below 128, modulo 4: Baxter's joint_states, the youBot's
// joint_states, the youBot's odom, a tracked body's pose (byte 0 / 4 picks the body), each
// decoded and then taken in; 128 and above: one of the 15 message types of bridge/ros_messages.h
// (byte 0 - 128, modulo 15), decoded only. Beyond "no crash, no sanitizer report": a malformed
// frame is an error naming its type and a place inside the frame; a decoded message re-encodes
// to as many bytes and decodes again; a state message that decodes is accepted or counted as
// rejected, never dropped silently.
// Seeds: fuzz/corpus/ros_wire (each state topic's message as serve-ros publishes it, truncated;
// the 266-byte JointState of session 16's finding; a brics_actuator JointVelocities).
#include <mujoco/mujoco.h>

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "bridge/bridge_config.h"
#include "bridge/ros_messages.h"
#include "bridge/ros_wire.h"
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

// Decodes the frame as a Message and checks the decoder's promises; true when it is one.
template <typename Message>
bool Decode(const std::uint8_t* bytes, std::size_t size, Message* message) {
  const std::optional<bridge::WireError> error = bridge::DecodeWire(bytes, size, message);
  if (error) {
    Require(!error->type.empty() && error->size == size && error->offset <= size &&
            error->left <= size - error->offset);
    Require(error->fault == bridge::WireFault::kTrailingBytes || !error->field.empty());
    return false;
  }
  std::vector<std::uint8_t> again;
  bridge::EncodeWire(*message, &again);
  Require(again.size() == size);
  Message copy;
  Require(!bridge::DecodeWire(again.data(), again.size(), &copy));
  return true;
}

// The other types, decoded only (those of serve-ros's subscriptions and the bridge's others).
void DecodeOnly(int type, const std::uint8_t* bytes, std::size_t size) {
  switch (type) {
    // clang-format off
    case 0: { bridge::ClockMsg m; Decode(bytes, size, &m); break; }
    case 1: { bridge::BoolMsg m; Decode(bytes, size, &m); break; }
    case 2: { bridge::StringMsg m; Decode(bytes, size, &m); break; }
    case 3: { bridge::JointStateMsg m; Decode(bytes, size, &m); break; }
    case 4: { bridge::JointCommandMsg m; Decode(bytes, size, &m); break; }
    case 5: { bridge::EndEffectorCommandMsg m; Decode(bytes, size, &m); break; }
    case 6: { bridge::EndEffectorStateMsg m; Decode(bytes, size, &m); break; }
    case 7: { bridge::HeadPanCommandMsg m; Decode(bytes, size, &m); break; }
    case 8: { bridge::TwistMsg m; Decode(bytes, size, &m); break; }
    case 9: { bridge::OdometryMsg m; Decode(bytes, size, &m); break; }
    case 10: { bridge::PoseStampedMsg m; Decode(bytes, size, &m); break; }
    case 11: { bridge::ImuMsg m; Decode(bytes, size, &m); break; }
    case 12: { bridge::ImageMsg m; Decode(bytes, size, &m); break; }
    case 13: { bridge::JointPositionsMsg m; Decode(bytes, size, &m); break; }
    default: { bridge::JointVelocitiesMsg m; Decode(bytes, size, &m); break; }
      // clang-format on
  }
}

}  // namespace

// The cell is built before the first input, so that it does not count against its -timeout.
extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  static_cast<void>(conchrc::fuzz::SharedFixture<Fixture>());
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  if (data[0] >= 128) {
    DecodeOnly((data[0] - 128) % 15, data + 1, size - 1);
    return 0;
  }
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
      delivered = Decode(body, length, &m);
      if (delivered) {
        intake.OnJointState(
            topic % 4 == 0 ? bridge::StateSource::kBaxter : bridge::StateSource::kYoubot, m);
      }
      break;
    }
    case 2: {
      bridge::OdometryMsg m;
      delivered = Decode(body, length, &m);
      if (delivered) intake.OnOdometry(m);
      break;
    }
    default: {
      const int bodies = static_cast<int>(mirror.config().tracked_bodies.size());
      bridge::PoseStampedMsg m;
      delivered = bodies > 0 && Decode(body, length, &m);
      if (delivered) intake.OnPose(topic / 4 % bodies, m);
      break;
    }
  }
  Require(Counted(intake) == (delivered ? 1 : 0));
  return 0;
}
