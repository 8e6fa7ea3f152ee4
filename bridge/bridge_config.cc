#include "bridge/bridge_config.h"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

namespace conchrc::bridge {
namespace {

using twin::YamlReader;

// [bytes] a bridge file is a few KiB; anything this large is not one
constexpr std::uintmax_t kMaxBridgeFileBytes = 1u << 20;

void ReadTopic(YamlReader& reader, const std::string& key, std::string* topic) {
  reader.Read(key, topic);
  if (!IsValidRosName(*topic)) {
    reader.Fail(reader.Get(key), reader.Key(key),
                "expected a ROS topic name (letters, digits, '_', '/', '~'; starting with a "
                "letter, '/' or '~'; no '//' and no trailing '/'), got '" +
                    *topic + "'");
  }
}

void ReadName(YamlReader& reader, const std::string& key, std::string* name) {
  reader.Read(key, name);
  if (name->empty()) reader.Fail(reader.Get(key), reader.Key(key), "expected a non-empty string");
}

// A positive number up to `high` (rates, times, limits: zero would divide or stop everything).
void ReadPositive(YamlReader& reader, const std::string& key, double* value, double high) {
  reader.Read(key, value);
  if (!(*value > 0.0 && *value <= high)) {
    reader.Fail(reader.Get(key), reader.Key(key),
                "expected a number in (0, " + YamlReader::Number(high) + "]");
  }
}

// A mapping `from: to` of names read in file order, each side unique. `what` names the two sides
// in errors ("twin joint" and "robot joint").
template <typename Mapping>
std::vector<Mapping> ReadMappings(YamlReader& reader, const std::string& key,
                                  const std::string& from_what, const std::string& to_what,
                                  std::vector<Mapping> defaults, std::string Mapping::*from,
                                  std::string Mapping::*to) {
  const YAML::Node node = reader.Get(key);
  if (!node) return defaults;
  if (!node.IsMap() || node.size() == 0) {
    reader.Fail(node, reader.Key(key),
                "expected a non-empty mapping of " + from_what + " -> " + to_what + " names");
  }
  YamlReader::RejectDuplicateKeys(node, reader.source(), reader.Key(key));
  std::vector<Mapping> mappings;
  std::set<std::string> targets;
  for (const auto& entry : node) {
    const std::string name = entry.first.Scalar();
    const std::string entry_key = reader.Key(key) + "." + name;
    if (!entry.second.IsScalar() || entry.second.Scalar().empty()) {
      reader.Fail(entry.second, entry_key, "expected a " + to_what + " name");
    }
    if (name.empty()) reader.Fail(entry.first, entry_key, "expected a " + from_what + " name");
    Mapping mapping;
    mapping.*from = name;
    mapping.*to = entry.second.Scalar();
    mapping.line = entry.first.Mark().line + 1;
    if (!targets.insert(mapping.*to).second) {
      reader.Fail(entry.second, entry_key,
                  "expected each " + to_what + " once, '" + mapping.*to + "' is given twice");
    }
    mappings.push_back(std::move(mapping));
  }
  return mappings;
}

std::vector<JointMapping> SameNames(const std::vector<std::string>& names) {
  std::vector<JointMapping> mappings;
  for (const std::string& name : names) mappings.push_back({name, name, 0});
  return mappings;
}

void ReadBaxter(YamlReader& reader, BaxterBridgeConfig* baxter) {
  ReadTopic(reader, "left_joint_command", &baxter->left_joint_command);
  ReadTopic(reader, "right_joint_command", &baxter->right_joint_command);
  ReadTopic(reader, "joint_states", &baxter->joint_states);
  ReadTopic(reader, "left_gripper_command", &baxter->left_gripper_command);
  ReadTopic(reader, "right_gripper_command", &baxter->right_gripper_command);
  ReadTopic(reader, "left_gripper_state", &baxter->left_gripper_state);
  ReadTopic(reader, "right_gripper_state", &baxter->right_gripper_state);
  ReadTopic(reader, "head_pan", &baxter->head_pan);
  ReadTopic(reader, "head_camera", &baxter->head_camera);
  ReadTopic(reader, "enable", &baxter->enable);
  ReadTopic(reader, "state", &baxter->state);
  ReadPositive(reader, "enable_timeout", &baxter->enable_timeout, 600.0);
  std::uint64_t id = baxter->gripper_id;
  reader.Read("gripper_id", &id);
  if (id > 0xffffffffu) {
    reader.Fail(reader.Get("gripper_id"), reader.Key("gripper_id"),
                "expected an unsigned 32-bit integer");
  }
  baxter->gripper_id = static_cast<std::uint32_t>(id);
  baxter->joints =
      ReadMappings<JointMapping>(reader, "joints", "twin joint", "robot joint", baxter->joints,
                                 &JointMapping::twin, &JointMapping::robot);
  ReadName(reader, "camera", &baxter->camera);
  reader.ReadInt("camera_width", &baxter->camera_width, 16, 4096);
  reader.ReadInt("camera_height", &baxter->camera_height, 16, 4096);
  ReadPositive(reader, "camera_rate", &baxter->camera_rate, 100.0);
  reader.Finish();
}

void ReadYoubot(YamlReader& reader, YoubotBridgeConfig* youbot) {
  ReadTopic(reader, "cmd_vel", &youbot->cmd_vel);
  ReadTopic(reader, "odom", &youbot->odom);
  ReadTopic(reader, "joint_states", &youbot->joint_states);
  ReadTopic(reader, "arm_position_command", &youbot->arm_position_command);
  ReadTopic(reader, "arm_velocity_command", &youbot->arm_velocity_command);
  ReadTopic(reader, "gripper_position_command", &youbot->gripper_position_command);
  ReadName(reader, "position_unit", &youbot->position_unit);
  ReadName(reader, "velocity_unit", &youbot->velocity_unit);
  ReadName(reader, "gripper_unit", &youbot->gripper_unit);
  ReadPositive(reader, "gripper_max", &youbot->gripper_max, 0.1);
  ReadTopic(reader, "odom_frame", &youbot->odom_frame);
  ReadTopic(reader, "base_frame", &youbot->base_frame);
  youbot->joints =
      ReadMappings<JointMapping>(reader, "joints", "twin joint", "robot joint", youbot->joints,
                                 &JointMapping::twin, &JointMapping::robot);
  ReadName(reader, "base_x", &youbot->base_x);
  ReadName(reader, "base_y", &youbot->base_y);
  ReadName(reader, "base_theta", &youbot->base_theta);
  reader.Finish();
}

void ReadLimits(YamlReader& reader, LimitsConfig* limits) {
  ReadPositive(reader, "arm_joint_velocity", &limits->arm_joint_velocity, 10.0);
  ReadPositive(reader, "base_linear_velocity", &limits->base_linear_velocity, 5.0);
  ReadPositive(reader, "base_angular_velocity", &limits->base_angular_velocity, 10.0);
  ReadPositive(reader, "head_pan_velocity", &limits->head_pan_velocity, 10.0);
  reader.Finish();
}

void ReadMotionCapture(YamlReader& reader, MotionCaptureConfig* mocap) {
  ReadTopic(reader, "topic_prefix", &mocap->topic_prefix);
  ReadTopic(reader, "topic_suffix", &mocap->topic_suffix);
  if (mocap->topic_suffix[0] == '/' || mocap->topic_suffix[0] == '~') {
    reader.Fail(reader.Get("topic_suffix"), reader.Key("topic_suffix"),
                "expected a relative name (the part after the body's name)");
  }
  ReadTopic(reader, "frame_id", &mocap->frame_id);
  ReadPositive(reader, "rate", &mocap->rate, 1000.0);
  mocap->bodies = ReadMappings<BodyMapping>(reader, "bodies", "motion-capture body", "twin body",
                                            mocap->bodies, &BodyMapping::mocap, &BodyMapping::twin);
  for (const BodyMapping& body : mocap->bodies) {
    if (!IsValidRosName(body.mocap) || body.mocap.find('/') != std::string::npos ||
        body.mocap[0] == '~') {
      reader.Fail(reader.Get("bodies"), reader.Key("bodies") + "." + body.mocap,
                  "expected a body name usable in a topic (letters, digits, '_')");
    }
  }
  reader.Finish();
}

}  // namespace

bool IsValidRosName(const std::string& name) {
  if (name.empty()) return false;
  const char first = name[0];
  if (!(std::isalpha(static_cast<unsigned char>(first)) || first == '/' || first == '~')) {
    return false;
  }
  for (std::size_t i = 0; i < name.size(); ++i) {
    const char c = name[i];
    const bool allowed =
        std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '/' || (c == '~' && i == 0);
    if (!allowed) return false;
    if (c == '/' && i + 1 < name.size() && name[i + 1] == '/') return false;
  }
  return name.size() == 1 || name.back() != '/';
}

BridgeConfig DefaultBridgeConfig() {
  BridgeConfig config;
  config.source = "<defaults>";
  std::vector<std::string> baxter;
  for (const char* side : {"left", "right"}) {
    for (const char* joint : {"s0", "s1", "e0", "e1", "w0", "w1", "w2"}) {
      baxter.push_back(std::string(side) + "_" + joint);
    }
  }
  baxter.push_back("head_pan");
  for (const char* side : {"left", "right"}) {
    for (const char* finger : {"l", "r"}) {
      baxter.push_back(std::string(side) + "_gripper_" + finger + "_finger_joint");
    }
  }
  config.baxter.joints = SameNames(baxter);
  config.youbot.joints =
      SameNames({"arm_joint_1", "arm_joint_2", "arm_joint_3", "arm_joint_4", "arm_joint_5",
                 "gripper_finger_joint_l", "gripper_finger_joint_r"});
  for (const char* body :
       {"object_0", "object_1", "object_2", "object_3", "faulty_box", "non_faulty_box"}) {
    config.motion_capture.bodies.push_back({body, body, 0});
  }
  return config;
}

BridgeConfig ParseBridgeConfig(const std::string& yaml_text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(twin::NormalizeLineEnds(yaml_text));
  } catch (const YAML::Exception& error) {
    throw BridgeConfigError(source + ":" + std::to_string(error.mark.line + 1) +
                            ": not valid YAML: " + error.msg);
  }
  BridgeConfig config = DefaultBridgeConfig();
  config.source = source;
  YamlReader reader(root, source, "");
  ReadPositive(reader, "control_rate", &config.control_rate, 1000.0);
  ReadPositive(reader, "joint_state_rate", &config.joint_state_rate, 1000.0);
  ReadPositive(reader, "real_time_factor", &config.real_time_factor, 100.0);
  ReadPositive(reader, "clock_rate", &config.clock_rate, 1000.0);
  ReadPositive(reader, "watchdog_age", &config.watchdog_age, 10.0);
  ReadPositive(reader, "command_timeout", &config.command_timeout, 10.0);
  ReadPositive(reader, "divergence_bound", &config.divergence_bound, 10.0);
  reader.ReadNumber("divergence_time", &config.divergence_time, 0.0, 60.0);
  // each section is a mapping read strictly, like the root
  const auto section = [&](const std::string& key, auto read) {
    const YAML::Node node = reader.Get(key);
    if (!node) return;
    if (!node.IsMap()) reader.Fail(node, key, "expected a mapping");
    YamlReader child(node, source, key);
    read(child);
  };
  section("baxter", [&](YamlReader& r) { ReadBaxter(r, &config.baxter); });
  section("youbot", [&](YamlReader& r) { ReadYoubot(r, &config.youbot); });
  section("limits", [&](YamlReader& r) { ReadLimits(r, &config.limits); });
  section("motion_capture", [&](YamlReader& r) { ReadMotionCapture(r, &config.motion_capture); });
  section("operator_imu", [&](YamlReader& r) {
    ReadTopic(r, "topic", &config.operator_imu.topic);
    ReadTopic(r, "frame_id", &config.operator_imu.frame_id);
    r.Finish();
  });
  reader.Finish();
  return config;
}

BridgeConfig LoadBridgeConfig(const std::string& path) {
  // a device or FIFO would be read forever: a regular file of sane size only
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw BridgeConfigError(path + ": cannot open the bridge file (" +
                            (error ? error.message() : std::string("not a regular file")) + ")");
  }
  if (std::filesystem::file_size(path, error) > kMaxBridgeFileBytes) {
    throw BridgeConfigError(path + ": the bridge file is larger than 1 MiB");
  }
  std::ifstream file(path);
  if (!file) throw BridgeConfigError(path + ": cannot open the bridge file");
  std::stringstream text;
  text << file.rdbuf();
  return ParseBridgeConfig(text.str(), path);
}

std::string DefaultBridgeConfigPath(const std::string& models_dir) {
  return (std::filesystem::path(models_dir) / "bridge" / "paper_cell.yaml").string();
}

}  // namespace conchrc::bridge
