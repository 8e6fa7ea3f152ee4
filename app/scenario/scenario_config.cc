#include "app/scenario/scenario_config.h"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "twin/cell.h"
#include "twin/yaml_reader.h"

namespace conchrc::app {
namespace {

std::string Resolve(const std::string& base_dir, const std::string& path) {
  if (path.empty() || std::filesystem::path(path).is_absolute() || base_dir.empty()) return path;
  return (std::filesystem::path(base_dir) / path).lexically_normal().string();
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
  reader.ReadNumber("control_period", &config->control_period, 0.001, 0.1);
  reader.ReadNumber("max_time", &config->max_time, 1, 1e6);
  reader.ReadNumber("stall_time", &config->stall_time, 1, 1e6);
  if (const YAML::Node faults = reader.Get("faults")) {
    twin::YamlReader f(faults, source, "faults");
    f.ReadNumber("youbot_grasp_failure", &config->youbot_grasp_failure, 0, 1);
    f.ReadNumber("youbot_drop", &config->youbot_drop, 0, 1);
    f.ReadNumber("baxter_grasp_failure", &config->baxter_grasp_failure, 0, 1);
    f.ReadNumber("sloppy_gesture", &config->sloppy_gesture, 0, 1);
    f.ReadNumber("misclassification", &config->misclassification, 0, 1);
    f.Finish();
  }
  if (const YAML::Node gestures = reader.Get("gestures")) {
    twin::YamlReader g(gestures, source, "gestures");
    g.ReadInt("attempts", &config->gesture_attempts, 1, 20);
    g.ReadNumber("recognition_window", &config->recognition_window, 0.1, 10);
    g.Finish();
  }
  if (const YAML::Node inspection = reader.Get("inspection")) {
    twin::YamlReader i(inspection, source, "inspection");
    i.Read("camera", &config->inspection_camera);
    i.ReadInt("width", &config->view_width, 16, 4096);
    i.ReadInt("height", &config->view_height, 16, 4096);
    i.ReadInt("views", &config->views, 1, 36);
    i.ReadNumber("min_confidence", &config->min_confidence, 0, 1);
    i.Finish();
  }
  if (const YAML::Node human = reader.Get("operator")) {
    twin::YamlReader o(human, source, "operator");
    o.ReadNumber("reaction_median", &config->reaction_median, 0.05, 5);
    o.ReadNumber("walk_speed", &config->walk_speed, 0.3, 2);
    o.ReadNumber("deviation", &config->deviation, 0, 1);
    o.ReadNumber("pace", &config->operator_pace, 0.7, 1.4);
    o.Finish();
  }
  if (const YAML::Node timing = reader.Get("timing")) {
    twin::YamlReader t(timing, source, "timing");
    t.ReadNumber("baxter_speed", &config->baxter_speed, 0.5, 1);
    t.ReadNumber("youbot_speed", &config->youbot_speed, 0.5, 1);
    t.ReadNumber("gripper_settle", &config->gripper_settle, 0, 2);
    t.ReadNumber("view_settle", &config->view_settle, 0.05, 2);
    t.Finish();
  }
  if (const YAML::Node scene = reader.Get("scene")) {
    twin::YamlReader s(scene, source, "scene");
    s.ReadNumber("position_noise", &config->position_noise, 0, 0.1);
    s.ReadNumber("orientation_noise", &config->orientation_noise, 0, 0.5);
    s.ReadNumber("dropout", &config->dropout, 0, 1);
    // at least 1 Hz; the physics rate bounds it from above (twin::SceneObserver checks)
    s.ReadNumber("rate", &config->scene_rate, 1, 1000);
    s.ReadNumber("max_age", &config->max_age, 0.001, 60);
    s.ReadNumber("max_wait", &config->max_wait, 0, 600);
    s.Finish();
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
  return {{"source", c.source},
          {"mode", report::ToString(c.mode)},
          {"cell", c.cell},
          {"graph", c.graph},
          {"sequential_graph", c.sequential_graph},
          {"har_models", c.har_models},
          {"control_period", c.control_period},
          {"max_time", c.max_time},
          {"stall_time", c.stall_time},
          {"faults",
           {{"youbot_grasp_failure", c.youbot_grasp_failure},
            {"youbot_drop", c.youbot_drop},
            {"baxter_grasp_failure", c.baxter_grasp_failure},
            {"sloppy_gesture", c.sloppy_gesture},
            {"misclassification", c.misclassification}}},
          {"gestures",
           {{"attempts", c.gesture_attempts}, {"recognition_window", c.recognition_window}}},
          {"inspection",
           {{"camera", c.inspection_camera},
            {"width", c.view_width},
            {"height", c.view_height},
            {"views", c.views},
            {"min_confidence", c.min_confidence}}},
          {"operator",
           {{"reaction_median", c.reaction_median},
            {"walk_speed", c.walk_speed},
            {"deviation", c.deviation},
            {"pace", c.operator_pace}}},
          {"timing",
           {{"baxter_speed", c.baxter_speed},
            {"youbot_speed", c.youbot_speed},
            {"gripper_settle", c.gripper_settle},
            {"view_settle", c.view_settle}}},
          {"scene",
           {{"position_noise", c.position_noise},
            {"orientation_noise", c.orientation_noise},
            {"dropout", c.dropout},
            {"rate", c.scene_rate},
            {"max_age", c.max_age},
            {"max_wait", c.max_wait}}}};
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
