#include "app/scenario/scenario_config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string_view>

#include "twin/cell.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

std::string Resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
}

// Every scalar key of the scenario file (beside `mode` and the file paths), in reading order:
// the parser and the manifest's copy (ToJson) both walk this one list, so they cannot drift.
struct Key {
  const char* section;  // "" for the top level
  const char* name;
  double ScenarioConfig::*number = nullptr;
  int ScenarioConfig::*integer = nullptr;
  std::string ScenarioConfig::*text = nullptr;
  double low = 0.0, high = 0.0;  // the accepted range of a number or an integer
};

using C = ScenarioConfig;
const Key kKeys[] = {
    {.section = "",
     .name = "control_period",
     .number = &C::control_period,
     .low = 0.001,
     .high = 0.1},
    {.section = "", .name = "max_time", .number = &C::max_time, .low = 1, .high = 1e6},
    {.section = "", .name = "stall_time", .number = &C::stall_time, .low = 1, .high = 1e6},
    {.section = "faults",
     .name = "youbot_grasp_failure",
     .number = &C::youbot_grasp_failure,
     .low = 0,
     .high = 1},
    {.section = "faults", .name = "youbot_drop", .number = &C::youbot_drop, .low = 0, .high = 1},
    {.section = "faults",
     .name = "baxter_grasp_failure",
     .number = &C::baxter_grasp_failure,
     .low = 0,
     .high = 1},
    {.section = "faults",
     .name = "sloppy_gesture",
     .number = &C::sloppy_gesture,
     .low = 0,
     .high = 1},
    {.section = "faults",
     .name = "misclassification",
     .number = &C::misclassification,
     .low = 0,
     .high = 1},
    {.section = "gestures",
     .name = "attempts",
     .integer = &C::gesture_attempts,
     .low = 1,
     .high = 20},
    {.section = "gestures",
     .name = "recognition_window",
     .number = &C::recognition_window,
     .low = 0.1,
     .high = 10},
    {.section = "inspection", .name = "camera", .text = &C::inspection_camera},
    {.section = "inspection", .name = "width", .integer = &C::view_width, .low = 16, .high = 4096},
    {.section = "inspection",
     .name = "height",
     .integer = &C::view_height,
     .low = 16,
     .high = 4096},
    {.section = "inspection", .name = "views", .integer = &C::views, .low = 1, .high = 36},
    {.section = "inspection", .name = "min_views", .integer = &C::min_views, .low = 1, .high = 36},
    {.section = "inspection", .name = "save_views", .text = &C::save_views},
    {.section = "inspection",
     .name = "min_confidence",
     .number = &C::min_confidence,
     .low = 0,
     .high = 1},
    {.section = "operator",
     .name = "reaction_median",
     .number = &C::reaction_median,
     .low = 0.05,
     .high = 5},
    {.section = "operator", .name = "walk_speed", .number = &C::walk_speed, .low = 0.3, .high = 2},
    {.section = "operator", .name = "deviation", .number = &C::deviation, .low = 0, .high = 1},
    {.section = "operator", .name = "pace", .number = &C::operator_pace, .low = 0.7, .high = 1.4},
    {.section = "timing",
     .name = "baxter_speed",
     .number = &C::baxter_speed,
     .low = 0.5,
     .high = 1},
    {.section = "timing",
     .name = "youbot_speed",
     .number = &C::youbot_speed,
     .low = 0.5,
     .high = 1},
    {.section = "timing",
     .name = "gripper_settle",
     .number = &C::gripper_settle,
     .low = 0,
     .high = 2},
    {.section = "timing", .name = "view_settle", .number = &C::view_settle, .low = 0.05, .high = 2},
    {.section = "timing",
     .name = "youbot_gripper_dwell",
     .number = &C::youbot_gripper_dwell,
     .low = 0,
     .high = 4},
    {.section = "timing", .name = "base_settle", .number = &C::base_settle, .low = 0, .high = 3},
    {.section = "scene",
     .name = "position_noise",
     .number = &C::position_noise,
     .low = 0,
     .high = 0.1},
    {.section = "scene",
     .name = "orientation_noise",
     .number = &C::orientation_noise,
     .low = 0,
     .high = 0.5},
    {.section = "scene", .name = "dropout", .number = &C::dropout, .low = 0, .high = 1},
    // at least 1 Hz; the physics rate bounds it from above (twin::SceneObserver checks)
    {.section = "scene", .name = "rate", .number = &C::scene_rate, .low = 1, .high = 1000},
    {.section = "scene", .name = "max_age", .number = &C::max_age, .low = 0.001, .high = 60},
    {.section = "scene", .name = "max_wait", .number = &C::max_wait, .low = 0, .high = 600},
    {.section = "scene", .name = "average", .number = &C::scene_average, .low = 0, .high = 1},
};
constexpr const char* kSections[] = {"faults",   "gestures", "inspection",
                                     "operator", "timing",   "scene"};

void ReadKey(const Key& key, twin::YamlReader& reader, ScenarioConfig* config) {
  if (key.number) {
    reader.ReadNumber(key.name, &(config->*key.number), key.low, key.high);
  } else if (key.integer) {
    reader.ReadInt(key.name, &(config->*key.integer), static_cast<int>(key.low),
                   static_cast<int>(key.high));
  } else {
    reader.Read(key.name, &(config->*key.text));
  }
}

nlohmann::json ValueOf(const Key& key, const ScenarioConfig& config) {
  if (key.number) return config.*key.number;
  if (key.integer) return config.*key.integer;
  return config.*key.text;
}

void Parse(const YAML::Node& root, const std::string& source, const std::string& base_dir,
           ScenarioConfig* config) {
  twin::YamlReader reader(root, source, "");
  std::string mode = report::ToString(config->mode);
  reader.Read("mode", &mode);
  if (const std::optional<report::PlanningMode> parsed = report::ParsePlanningMode(mode)) {
    config->mode = *parsed;
  } else {
    reader.Fail(reader.Get("mode"), "mode", "expected concurrent or sequential");
  }
  std::string path;
  for (auto [key, target] : {std::pair{"cell", &config->cell}, std::pair{"graph", &config->graph},
                             std::pair{"sequential_graph", &config->sequential_graph},
                             std::pair{"har_models", &config->har_models}}) {
    path.clear();
    reader.Read(key, &path);
    if (!path.empty()) *target = Resolve(base_dir, path);
  }
  for (const Key& key : kKeys) {
    if (*key.section == '\0') ReadKey(key, reader, config);
  }
  for (const char* section : kSections) {
    const YAML::Node node = reader.Get(section);
    if (!node) continue;
    twin::YamlReader section_reader(node, source, section);
    for (const Key& key : kKeys) {
      if (std::string_view(key.section) == section) ReadKey(key, section_reader, config);
    }
    section_reader.Finish();
  }
  reader.Finish();
}

}  // namespace

ScenarioConfig ParseScenarioConfig(const std::string& yaml, const std::string& source,
                                   const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception& error) {
    throw twin::ConfigError(source + ":" + std::to_string(error.mark.line + 1) +
                            ": not valid YAML: " + error.msg);
  }
  ScenarioConfig config;
  config.source = source;
  const std::string models = twin::DefaultModelsDir();
  config.graph = models + "/graphs/inspection.yaml";
  config.sequential_graph = models + "/graphs/inspection_sequential.yaml";
  config.har_models = models + "/har/gestures.txt";  // the shipped scenario file's
  Parse(root, source, base_dir, &config);
  return config;
}

ScenarioConfig LoadScenarioConfig(const std::string& path) {
  if (path.empty())
    return LoadScenarioConfig(twin::DefaultModelsDir() + "/scenario/inspection.yaml");
  std::ifstream file(path);
  if (!file) throw twin::ConfigError(path + ": cannot open the scenario file");
  std::stringstream text;
  text << file.rdbuf();
  return ParseScenarioConfig(text.str(), path,
                             std::filesystem::absolute(path).parent_path().string());
}

void ApplyScenarioOverride(ScenarioConfig* config, const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw twin::ConfigError("--set " + assignment + ": expected key=value");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  const std::size_t dot = key.find('.');
  const std::string yaml = dot == std::string::npos ? key + ": " + value + "\n"
                                                    : key.substr(0, dot) + ":\n  " +
                                                          key.substr(dot + 1) + ": " + value + "\n";
  YAML::Node root;
  try {
    root = YAML::Load(yaml);
  } catch (const YAML::Exception&) {
    throw twin::ConfigError("--set " + assignment + ": not a valid value");
  }
  Parse(root, "--set " + assignment, "", config);
}

nlohmann::json ToJson(const ScenarioConfig& c) {
  nlohmann::json json = {
      {"source", c.source}, {"mode", report::ToString(c.mode)},       {"cell", c.cell},
      {"graph", c.graph},   {"sequential_graph", c.sequential_graph}, {"har_models", c.har_models}};
  for (const Key& key : kKeys) {
    nlohmann::json& where = *key.section == '\0' ? json : json[key.section];
    where[key.name] = ValueOf(key, c);
  }
  return json;
}

std::vector<report::PlanningMode> ModesFor(const std::string& option,
                                           const ScenarioConfig& scenario) {
  if (option.empty()) return {scenario.mode};
  if (option == "both")
    return {report::PlanningMode::kConcurrent, report::PlanningMode::kSequential};
  if (const std::optional<report::PlanningMode> mode = report::ParsePlanningMode(option)) {
    return {*mode};
  }
  throw twin::ConfigError("--mode: expected concurrent, sequential or both, got '" + option + "'");
}

}  // namespace conchrc::app
