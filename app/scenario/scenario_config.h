// The scenario file: every parameter of a run of the inspection scenario, with defaults.
//
// Paths are relative to the scenario file's folder. Loading rejects unknown keys and
// out-of-range values naming the file, line and key; overrides from the command line
// (`--set key=value`, dotted keys) go through the same validation. The resolved configuration is
// written into the run's manifest so a run can be repeated exactly.
#ifndef CONCHRC_APP_SCENARIO_SCENARIO_CONFIG_H_
#define CONCHRC_APP_SCENARIO_SCENARIO_CONFIG_H_

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "app/report/planning_mode.h"

namespace conchrc::app {

struct ScenarioConfig {
  std::string source = "<defaults>";
  // The mode `conchrc run` plans in when --mode is not given.
  report::PlanningMode mode = report::PlanningMode::kConcurrent;
  std::string cell;              // cell file; empty: the shipped one
  std::string graph;             // concurrent c-layer graph (models/graphs/inspection.yaml)
  std::string sequential_graph;  // the FlexHRC-equivalent single graph
  std::string har_models;        // trained gesture models (conchrc har train --out)
  double control_period = 0.01;  // [s], a multiple of the cell's timestep
  double max_time = 3600.0;      // simulated seconds before the run stops as stalled
  double stall_time = 300.0;     // simulated seconds without progress: stalled
  // Faults (probabilities per attempt, 0 .. 1).
  double youbot_grasp_failure = 0.1;
  double youbot_drop = 0.05;
  double baxter_grasp_failure = 0.0;
  double sloppy_gesture = 0.05;
  double misclassification = 0.0;
  // Gestures: attempts before the gesture action fails; seconds after a gesture's end within
  // which the recognition must arrive.
  int gesture_attempts = 4;
  double recognition_window = 1.5;
  // Inspection: the camera rendered while the right arm rotates the object.
  std::string inspection_camera = "inspection_camera";
  int view_width = 640;
  int view_height = 480;
  int views = 6;  // views per inspection, 1 .. 36
  // Views taken before a confident one may end the inspection, 1 .. 36 (1: the first confident
  // view ends it; `views` or more: every view is taken, docs/calibration.md)
  int min_views = 1;
  double min_confidence = 0.7;  // below: na
  // When non-empty, every inspection view is written into this folder (created) as PNG,
  // seed-<objects.seed>_object_<n>_view_<k>.png, with the object mask the inspector got
  // (..._mask.png): to see why an inspection read as it did. Empty: nothing written.
  std::string save_views;
  // Operator variability.
  double reaction_median = 0.5;  // [s]
  double walk_speed = 1.3;       // [m/s] (comfortable adult gait, docs/operator.md)
  double deviation = 0.0;        // probability of not following a suggestion
  // The operator's pace: median of the per-run factor on every motion duration (walking speed
  // divided by it), 0.7 .. 1.4, the range the per-run factor is clamped to (docs/operator.md).
  double operator_pace = 1.0;
  // Timing of the robots (the parameters `conchrc calibrate` fits; docs/calibration.md):
  // fraction of the paper's speed limits the references cruise at (Baxter's arms; the youBot's
  // arm and base), 0.5 .. 1: never above the paper's limits (docs/calibration.md: why not lower).
  double baxter_speed = 1.0;
  double youbot_speed = 1.0;
  double gripper_settle = 0.05;  // [s] fingers still before an open or close is done, 0 .. 2
  double view_settle = 0.2;      // [s] the arm still before each inspection view, 0.05 .. 2
  // [s] the youBot's fingers held after a close on an object or an open at the hand-over, 0 .. 4
  double youbot_gripper_dwell = 0.0;
  double base_settle = 0.0;  // [s] the youBot's base held at its goal after a move, 0 .. 3
  // Scene perception: the motion-capture stand-in that grounds the robots' knowledge base
  // (app/scenario/execution_adapter.h, SceneFeed; docs/scenario.md). The noise defaults are of
  // the order of an eight-camera OptiTrack system's sub-millimetre precision. A depth camera's
  // 2-5 mm completes too: poses at rest are averaged first (`average`, perception/
  // static_pose_filter.h; docs/scenario.md, measured).
  double position_noise = 0.0005;   // sd per axis of the observed positions [m]
  double orientation_noise = 0.01;  // sd per axis of the observed rotation vector [rad]
  double dropout = 0.0;             // probability that one pose's sample is dropped
  double scene_rate = 120.0;        // samples per second of simulated time [Hz]
  double max_age = 0.25;            // oldest observation an action is grounded in [s]
  double max_wait = 2.0;            // how long an action waits for a fresher one, then fails [s]
  // The window over which a pose's observations are averaged while it stands still
  // (perception::StaticPoseFilter; 0: the latest sample as it is) [s]
  double scene_average = 0.25;

  // The graph a run in `run_mode` plans with: `graph` or `sequential_graph`.
  const std::string& GraphFor(report::PlanningMode run_mode) const {
    return run_mode == report::PlanningMode::kSequential ? sequential_graph : graph;
  }
};

// Reads a scenario file (`path` empty: defaults with the shipped files). Throws
// twin::ConfigError naming the file, line and key.
ScenarioConfig LoadScenarioConfig(const std::string& path);
ScenarioConfig ParseScenarioConfig(const std::string& yaml, const std::string& source,
                                   const std::string& base_dir);
// `key=value`; throws twin::ConfigError naming the key.
void ApplyScenarioOverride(ScenarioConfig* config, const std::string& assignment);
nlohmann::json ToJson(const ScenarioConfig& config);

// The modes a command's `--mode NAME` runs, in order: NAME's, both for "both", and the scenario
// file's `mode` when NAME is empty (not given). Throws twin::ConfigError naming --mode otherwise.
std::vector<report::PlanningMode> ModesFor(const std::string& option,
                                           const ScenarioConfig& scenario);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SCENARIO_SCENARIO_CONFIG_H_
