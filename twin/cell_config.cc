#include "twin/cell_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <optional>
#include <regex>
#include <sstream>
#include <string>

#include "twin/cell_controllers.h"
#include "twin/cell_places.h"
#include "twin/yaml_reader.h"

namespace conchrc::twin {
namespace {

constexpr int kMaxObjects = 32;

void ParseRobot(const YAML::Node& node, const std::string& source, const std::string& path,
                RobotConfig* robot) {
  YamlReader reader(node, source, path);
  reader.Read("name", &robot->name);
  if (robot->name.empty()) reader.Fail(node, path + ".name", "expected a robot name");
  reader.Read("urdf", &robot->urdf);
  if (robot->urdf.empty()) reader.Fail(node, path + ".urdf", "expected the path of a URDF file");
  reader.ReadVector<3>("position", &robot->position);
  reader.ReadNumber("yaw", &robot->yaw, -10, 10);
  reader.ReadNumber("armature", &robot->armature, 0, 10);
  reader.Read("gravity_compensation", &robot->gravity_compensation);
  if (const YAML::Node gains = reader.Get("servo_gains")) {
    if (!gains.IsSequence()) reader.Fail(gains, path + ".servo_gains", "expected a list");
    for (std::size_t i = 0; i < gains.size(); ++i) {
      const std::string key = path + ".servo_gains[" + std::to_string(i) + "]";
      YamlReader gain_reader(gains[i], source, key);
      ServoGain gain;
      gain_reader.Read("match", &gain.match);
      try {
        std::regex check(gain.match);
      } catch (const std::regex_error&) {
        gain_reader.Fail(gains[i], key + ".match", "expected a valid regular expression");
      }
      gain_reader.ReadNumber("kp", &gain.kp, 1e-6, 1e7);
      gain_reader.ReadNumber("kv", &gain.kv, 0, 1e6);
      gain_reader.Finish();
      robot->servo_gains.push_back(gain);
    }
  }
  if (const YAML::Node home = reader.Get("home")) {
    if (!home.IsMap()) reader.Fail(home, path + ".home", "expected joint: position pairs");
    YamlReader::RejectDuplicateKeys(home, source, path + ".home");
    for (const auto& entry : home) {
      try {
        const double position = entry.second.as<double>();
        // a NaN home joint was only a MuJoCo warning after the build
        if (!std::isfinite(position)) throw YAML::BadConversion(entry.second.Mark());
        robot->home[entry.first.as<std::string>()] = position;
      } catch (const YAML::Exception&) {
        reader.Fail(entry.second, path + ".home." + entry.first.as<std::string>(),
                    "expected a finite number");
      }
    }
  }
  if (const YAML::Node sites = reader.Get("sites")) {
    if (!sites.IsMap()) reader.Fail(sites, path + ".sites", "expected site: link pairs");
    YamlReader::RejectDuplicateKeys(sites, source, path + ".sites");
    for (const auto& entry : sites) {
      if (!entry.second.IsScalar()) {
        reader.Fail(entry.second, path + ".sites." + entry.first.as<std::string>(),
                    "expected a link name");
      }
      robot->sites[entry.first.as<std::string>()] = entry.second.as<std::string>();
    }
  }
  if (const YAML::Node controllers = reader.Get("controllers")) {
    ParseControllers(controllers, source, path + ".controllers", &robot->controllers);
  }
  reader.Finish();
}

void ParseCamera(const YAML::Node& node, const std::string& source, const std::string& path,
                 CameraConfig* camera) {
  YamlReader reader(node, source, path);
  reader.Read("name", &camera->name);
  if (camera->name.empty()) reader.Fail(node, path + ".name", "expected a camera name");
  reader.Read("body", &camera->body);
  reader.ReadVector<3>("position", &camera->position);
  reader.ReadVector<3>("look_at", &camera->look_at);
  if ((camera->look_at - camera->position).norm() < 1e-6) {
    reader.Fail(node, path + ".look_at", "expected a point different from the position");
  }
  reader.ReadNumber("fovy", &camera->fovy, 1, 179);
  reader.ReadInt("width", &camera->width, 16, 4096);
  reader.ReadInt("height", &camera->height, 16, 4096);
  reader.Finish();
}

// Visual surfaces show a defect or none: an NA label cannot be rendered.
template <typename Fail>
void CheckSurfaceLabels(const ObjectsConfig& objects, Fail fail) {
  if (objects.surface != ObjectSurface::kVisual) return;
  for (const perception::InspectionLabel label : objects.labels) {
    if (label == perception::InspectionLabel::kNa) {
      fail("NA has no visual meaning with objects.surface visual");
    }
  }
}

void ParseObjects(const YAML::Node& node, const std::string& source, ObjectsConfig* objects) {
  YamlReader reader(node, source, "objects");
  reader.ReadInt("count", &objects->count, 1, kMaxObjects);
  if (const YAML::Node labels = reader.Get("labels")) {
    if (!labels.IsSequence()) reader.Fail(labels, "objects.labels", "expected a list");
    objects->labels.clear();
    // an empty list would mean no object (the count's range is 1 .. kMaxObjects)
    if (labels.size() == 0) {
      reader.Fail(labels, "objects.labels", "expected at least one label (FAULTY, NON_FAULTY, NA)");
    }
    for (const auto& label : labels) {
      if (!label.IsScalar()) {
        reader.Fail(label, "objects.labels",
                    "expected a list of labels (FAULTY, NON_FAULTY, NA), got a nested list or "
                    "mapping");
      }
      const std::optional<perception::InspectionLabel> parsed =
          perception::LabelFromPayload(label.Scalar());
      if (!parsed || label.Scalar() != perception::Payload(*parsed)) {
        reader.Fail(labels, "objects.labels",
                    "unknown label '" + label.Scalar() + "' (expected FAULTY, NON_FAULTY or NA)");
      }
      objects->labels.push_back(*parsed);
    }
  }
  reader.Read("seed", &objects->seed);
  reader.ReadNumber("radius", &objects->radius, 0.005, 0.2);
  reader.ReadNumber("height", &objects->height, 0.01, 0.5);
  reader.ReadNumber("mass", &objects->mass, 0.001, 10);
  reader.ReadNumber("min_separation", &objects->min_separation, 0, 10);
  std::string surface = ToString(objects->surface);
  reader.Read("surface", &surface);
  if (surface == "tag") {
    objects->surface = ObjectSurface::kTag;
  } else if (surface == "visual") {
    objects->surface = ObjectSurface::kVisual;
  } else {
    reader.Fail(reader.Get("surface"), "objects.surface",
                "expected tag or visual, got '" + surface + "'");
  }
  reader.Finish();
  CheckSurfaceLabels(*objects, [&](const std::string& message) {
    reader.Fail(reader.Get("labels") ? reader.Get("labels") : node, "objects.labels", message);
  });
  if (!objects->labels.empty() && static_cast<int>(objects->labels.size()) != objects->count) {
    reader.Fail(node, "objects.labels",
                "expected " + std::to_string(objects->count) + " labels (objects.count), got " +
                    std::to_string(objects->labels.size()));
  }
}

// [bytes] a cell description is a few KiB; anything this large is not one
constexpr std::uintmax_t kMaxCellFileBytes = 16u << 20;

}  // namespace

std::string ToString(ObjectSurface surface) {
  return surface == ObjectSurface::kVisual ? "visual" : "tag";
}

CellConfig ParseCellConfig(const std::string& yaml_text, const std::string& source,
                           const std::string& base_dir) {
  YAML::Node root;
  try {
    root = YAML::Load(NormalizeLineEnds(yaml_text));
  } catch (const YAML::Exception& error) {
    throw CellConfigError(source + ":" + std::to_string(error.mark.line + 1) +
                          ": not valid YAML: " + error.msg);
  }
  CellConfig config;
  config.source = source;
  config.base_dir = base_dir;
  YamlReader reader(root, source, "");
  reader.ReadNumber("timestep", &config.timestep, 1e-4, 1e-2);
  if (const YAML::Node robots = reader.Get("robots")) {
    if (!robots.IsSequence()) reader.Fail(robots, "robots", "expected a list");
    for (std::size_t i = 0; i < robots.size(); ++i) {
      RobotConfig robot;
      ParseRobot(robots[i], source, "robots[" + std::to_string(i) + "]", &robot);
      for (const RobotConfig& other : config.robots) {
        if (other.name == robot.name) {
          reader.Fail(robots[i], "robots[" + std::to_string(i) + "].name",
                      "a second robot named '" + robot.name + "' (names must be unique)");
        }
      }
      config.robots.push_back(std::move(robot));
    }
    CheckControllersUnique(config);
  }
  if (const YAML::Node table = reader.Get("table")) {
    YamlReader table_reader(table, source, "table");
    table_reader.ReadVector<3>("position", &config.table_position);
    table_reader.ReadVector<3>("size", &config.table_size);
    table_reader.Finish();
  }
  if (const YAML::Node boxes = reader.Get("boxes")) {
    if (!boxes.IsSequence()) reader.Fail(boxes, "boxes", "expected a list");
    for (std::size_t i = 0; i < boxes.size(); ++i) {
      const std::string key = "boxes[" + std::to_string(i) + "]";
      YamlReader box_reader(boxes[i], source, key);
      BoxConfig box;
      box_reader.Read("name", &box.name);
      if (box.name.empty()) box_reader.Fail(boxes[i], key + ".name", "expected a box name");
      box_reader.ReadVector<3>("position", &box.position);
      box_reader.ReadVector<3>("size", &box.size);
      box_reader.ReadVector<4>("rgba", &box.rgba);
      box_reader.Finish();
      config.boxes.push_back(box);
    }
  }
  if (const YAML::Node warehouse = reader.Get("warehouse")) {
    YamlReader warehouse_reader(warehouse, source, "warehouse");
    warehouse_reader.ReadVector<2>("center", &config.warehouse_center);
    warehouse_reader.ReadVector<2>("size", &config.warehouse_size);
    warehouse_reader.Finish();
  }
  if (const YAML::Node human = reader.Get("operator")) {
    YamlReader human_reader(human, source, "operator");
    human_reader.ReadVector<3>("position", &config.human.position);
    human_reader.ReadNumber("yaw", &config.human.yaw, -10, 10);
    human_reader.ReadNumber("height", &config.human.height, 1.4, 2.1);
    human_reader.Finish();
  }
  if (const YAML::Node cameras = reader.Get("cameras")) {
    if (!cameras.IsSequence()) reader.Fail(cameras, "cameras", "expected a list");
    for (std::size_t i = 0; i < cameras.size(); ++i) {
      CameraConfig camera;
      ParseCamera(cameras[i], source, "cameras[" + std::to_string(i) + "]", &camera);
      config.cameras.push_back(camera);
    }
  }
  if (const YAML::Node objects = reader.Get("objects")) {
    ParseObjects(objects, source, &config.objects);
  }
  if (const YAML::Node places = reader.Get("places")) {
    ParsePlaces(places, source, &config.places.emplace());
  }
  if (const YAML::Node render = reader.Get("render")) {
    YamlReader render_reader(render, source, "render");
    render_reader.ReadInt("offscreen_width", &config.offscreen_width, 16, 4096);
    render_reader.ReadInt("offscreen_height", &config.offscreen_height, 16, 4096);
    render_reader.Finish();
  }
  reader.Finish();
  return config;
}

CellConfig LoadCellConfig(const std::string& path) {
  // a device or FIFO (--cell /dev/zero) would be read forever: a regular file of sane size only
  std::error_code error;
  if (!std::filesystem::is_regular_file(path, error)) {
    throw CellConfigError(path + ": cannot open the cell file (" +
                          (error ? error.message() : std::string("not a regular file")) + ")");
  }
  if (std::filesystem::file_size(path, error) > kMaxCellFileBytes) {
    throw CellConfigError(path + ": the cell file is larger than " +
                          std::to_string(kMaxCellFileBytes >> 20) + " MiB");
  }
  std::ifstream file(path);
  if (!file) throw CellConfigError(path + ": cannot open the cell file");
  std::stringstream text;
  text << file.rdbuf();
  const std::string base_dir = std::filesystem::absolute(path).parent_path().string();
  return ParseCellConfig(text.str(), path, base_dir);
}

void ApplyOverride(CellConfig* config, const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos || equals == 0) {
    throw CellConfigError("override '" + assignment + "': expected key=value");
  }
  const std::string key = assignment.substr(0, equals);
  const std::string value = assignment.substr(equals + 1);
  // Re-parse the one key through the same validation as the file.
  std::string yaml;
  const std::size_t dot = key.find('.');
  if (dot == std::string::npos) {
    yaml = key + ": " + value + "\n";
  } else {
    yaml = key.substr(0, dot) + ":\n  " + key.substr(dot + 1) + ": " + value + "\n";
    if (key == "objects.labels") {
      // A label list sets the count too; validate both together.
      const auto count = 1 + std::count(value.begin(), value.end(), ',');
      yaml = "objects:\n  labels: [" + value + "]\n  count: " + std::to_string(count) + "\n";
    }
  }
  const CellConfig parsed = ParseCellConfig(yaml, "override '" + assignment + "'", "");
  if (key == "timestep") {
    config->timestep = parsed.timestep;
  } else if (key == "objects.count") {
    config->objects.count = parsed.objects.count;
    if (!config->objects.labels.empty() &&
        static_cast<int>(config->objects.labels.size()) != config->objects.count) {
      config->objects.labels.clear();  // drawn from the seed for the new count
    }
  } else if (key == "objects.labels") {
    config->objects.labels = parsed.objects.labels;
    config->objects.count = static_cast<int>(parsed.objects.labels.size());
  } else if (key == "objects.seed") {
    config->objects.seed = parsed.objects.seed;
  } else if (key == "objects.surface") {
    config->objects.surface = parsed.objects.surface;
  } else {
    throw CellConfigError("override '" + assignment +
                          "': this key cannot be overridden (expected timestep, objects.count, "
                          "objects.labels, objects.seed or objects.surface)");
  }
}

}  // namespace conchrc::twin
