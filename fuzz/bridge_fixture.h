// What the bridge's message targets (robot_commands, robot_states, ros_wire; issue 20) share:
// the default cell and the shipped bridge file, built once per process, the robots' joint names
// as the vocabulary message names are drawn from (fuzz/message_reader.h), a command sink that
// drops every frame, and the rule that a broken promise is a finding.
#ifndef CONCHRC_FUZZ_BRIDGE_FIXTURE_H_
#define CONCHRC_FUZZ_BRIDGE_FIXTURE_H_

#include <cstdlib>
#include <string>
#include <vector>

#include "bridge/bridge_config.h"
#include "control/mirror_hardware.h"
#include "twin/cell.h"
#include "twin/cell_config.h"

namespace conchrc::fuzz {

// A broken promise of the code under test is a finding, like a crash.
inline void Require(bool promise) {
  if (!promise) std::abort();
}

struct BridgeFixture {
  BridgeFixture()
      : cell(twin::Cell::Build(twin::LoadCellConfig(twin::DefaultCellPath()))),
        config(bridge::LoadBridgeConfig(bridge::DefaultBridgeConfigPath(CONCHRC_MODELS_DIR))) {
    for (const auto* joints : {&config.baxter.joints, &config.youbot.joints}) {
      for (const bridge::JointMapping& joint : *joints) names.push_back(joint.robot);
    }
    names.insert(names.end(), {"", "torso_t0", "arm_joint_9", "left_s0 "});
  }
  twin::Cell cell;
  bridge::BridgeConfig config;
  // the robots' joint names, then wrong ones (empty, Baxter's unmapped torso, no such joint, a
  // trailing space); a target may append more (the seeds rely on this order)
  std::vector<std::string> names;
};

// One fixture of type F (BridgeFixture or a target's own extension of it) per process, built on
// the first input and never freed: one cell for every input.
template <typename F = BridgeFixture>
const F& SharedFixture() {
  static const F* fixture = new F();
  return *fixture;
}

// The robots' end of the command stream, dropping every frame: the targets check each frame
// where it is made (MirrorHardware::last_frame).
class DiscardingCommandSink final : public control::CommandSink {
 public:
  void Send(const control::CommandFrame& /*frame*/) override {}
};

}  // namespace conchrc::fuzz

#endif  // CONCHRC_FUZZ_BRIDGE_FIXTURE_H_
