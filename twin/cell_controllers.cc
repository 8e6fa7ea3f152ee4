#include "twin/cell_controllers.h"

#include <string>

#include "twin/yaml_reader.h"

namespace conchrc::twin {
namespace {

bool IsBase(control::Agent agent) { return agent == control::Agent::kYoubotBase; }

std::string ChainKey(std::size_t robot, control::Agent agent) {
  return "robots[" + std::to_string(robot) + "].controllers." + std::string(ToString(agent));
}

// "key[i]" (built by appending: GCC 12 warns falsely of overlapping copies in `"[" + ...`)
std::string Indexed(const std::string& key, std::size_t i) {
  std::string indexed = key;
  indexed += '[';
  indexed += std::to_string(i);
  indexed += ']';
  return indexed;
}

// Remembers the line of each name below `chain_node` (a chain's mapping) in `chain->lines`.
void RecordLines(const YAML::Node& chain_node, ControllerChainConfig* chain) {
  for (const auto& entry : chain_node) {
    const std::string key = entry.first.Scalar();
    if (entry.second.IsSequence()) {
      for (std::size_t i = 0; i < entry.second.size(); ++i) {
        chain->lines[Indexed(key, i)] = entry.second[i].Mark().line + 1;
      }
    } else {
      chain->lines[key] = entry.second.Mark().line + 1;
    }
  }
}

// Throws naming the file, line and `key` (below the chain at `chain_key`) when `name` is not an
// object of `type` in `model`.
void Require(const CellConfig& config, const ControllerChainConfig& chain, const mjModel& model,
             mjtObj type, const std::string& name, const std::string& chain_key,
             const std::string& key, const char* what) {
  if (mj_name2id(&model, type, name.c_str()) >= 0) return;
  const auto line = chain.lines.find(key);
  const std::string at =
      line == chain.lines.end() ? std::string() : ":" + std::to_string(line->second);
  throw CellConfigError(config.source + at + ": " + chain_key + "." + key + ": no " + what + " '" +
                        name + "' in the cell's model");
}

}  // namespace

void ParseControllers(const YAML::Node& node, const std::string& source, const std::string& path,
                      std::vector<ControllerChainConfig>* chains) {
  YamlReader map_reader(node, source, path);
  if (!node.IsMap()) map_reader.Fail(node, path, "expected agent: chain pairs");
  for (const auto& entry : node) {
    const std::string name = entry.first.as<std::string>();
    const std::string key = path + "." + name;
    const std::optional<control::Agent> agent = control::AgentFromName(name);
    if (!agent) {
      map_reader.Fail(entry.first, key,
                      "unknown agent (expected baxter_left, baxter_right, youbot_arm or "
                      "youbot_base)");
    }
    YamlReader reader(entry.second, source, key);
    if (!entry.second.IsMap()) reader.Fail(entry.second, key, "expected a mapping");
    ControllerChainConfig chain;
    chain.agent = *agent;
    if (IsBase(*agent)) {
      reader.ReadNames("joints", &chain.joints, 3);
      reader.Read("body", &chain.body);
      if (chain.joints.empty()) reader.Fail(entry.second, key + ".joints", "expected x, y, theta");
      if (chain.body.empty()) reader.Fail(entry.second, key + ".body", "expected a body name");
    } else {
      reader.ReadNames("joints", &chain.joints);
      reader.Read("site", &chain.site);
      reader.ReadNames("fingers", &chain.fingers, 2);
      reader.ReadNames("finger_bodies", &chain.finger_bodies, 2);
      reader.ReadNumber("finger_open", &chain.finger_open, -1, 1);
      reader.ReadNumber("finger_closed", &chain.finger_closed, -1, 1);
      for (const char* required : {"joints", "site", "fingers", "finger_bodies", "finger_open"}) {
        if (!reader.Get(required)) {
          reader.Fail(entry.second, key + "." + required, "missing (arms need it)");
        }
      }
    }
    reader.Finish();
    RecordLines(entry.second, &chain);
    chains->push_back(std::move(chain));
  }
}

void CheckControllersUnique(const CellConfig& config) {
  std::size_t owner[control::kAgentCount];
  bool seen[control::kAgentCount] = {};
  for (std::size_t r = 0; r < config.robots.size(); ++r) {
    for (const ControllerChainConfig& chain : config.robots[r].controllers) {
      const auto a = static_cast<std::size_t>(chain.agent);
      if (seen[a]) {
        throw CellConfigError(config.source + ": " + ChainKey(r, chain.agent) +
                              ": the agent's controllers are given already in robots[" +
                              std::to_string(owner[a]) + "]");
      }
      seen[a] = true;
      owner[a] = r;
    }
  }
}

control::ControllerNames ResolveControllerNames(const CellConfig& config, const mjModel& model) {
  control::ControllerNames names;
  for (std::size_t r = 0; r < config.robots.size(); ++r) {
    for (const ControllerChainConfig& chain : config.robots[r].controllers) {
      const std::string key = ChainKey(r, chain.agent);
      for (std::size_t j = 0; j < chain.joints.size(); ++j) {
        Require(config, chain, model, mjOBJ_ACTUATOR, chain.joints[j], key, Indexed("joints", j),
                "joint servo");
      }
      if (IsBase(chain.agent)) {
        Require(config, chain, model, mjOBJ_BODY, chain.body, key, "body", "body");
        names.youbot_base = {chain.joints, chain.body};
        continue;
      }
      Require(config, chain, model, mjOBJ_SITE, chain.site, key, "site", "site");
      for (std::size_t f = 0; f < 2; ++f) {
        Require(config, chain, model, mjOBJ_ACTUATOR, chain.fingers[f], key, Indexed("fingers", f),
                "finger servo");
        Require(config, chain, model, mjOBJ_BODY, chain.finger_bodies[f], key,
                Indexed("finger_bodies", f), "body");
      }
      control::ArmNames arm{chain.joints,        chain.site,        chain.fingers,
                            chain.finger_bodies, chain.finger_open, chain.finger_closed};
      switch (chain.agent) {
        case control::Agent::kBaxterLeft:
          names.baxter_left = std::move(arm);
          break;
        case control::Agent::kBaxterRight:
          names.baxter_right = std::move(arm);
          break;
        case control::Agent::kYoubotArm:
          names.youbot_arm = std::move(arm);
          break;
        case control::Agent::kYoubotBase:
          break;
      }
    }
  }
  return names;
}

}  // namespace conchrc::twin
