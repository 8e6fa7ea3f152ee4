#include "app/scenario/scenario_config.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "twin/cell_config.h"

namespace conchrc::app {
namespace {

using report::PlanningMode;

TEST(ScenarioConfig, TheFilesModeIsTheDefaultOfMode) {
  const ScenarioConfig sequential = ParseScenarioConfig("mode: sequential\n", "scenario.yaml", "");
  EXPECT_EQ(sequential.mode, PlanningMode::kSequential);
  EXPECT_EQ(ModesFor("", sequential), std::vector<PlanningMode>{PlanningMode::kSequential});
  EXPECT_EQ(ModesFor("concurrent", sequential),
            std::vector<PlanningMode>{PlanningMode::kConcurrent});
  EXPECT_EQ(ModesFor("both", sequential),
            (std::vector<PlanningMode>{PlanningMode::kConcurrent, PlanningMode::kSequential}));
  EXPECT_EQ(LoadScenarioConfig("").mode, PlanningMode::kConcurrent);
  EXPECT_EQ(ToJson(sequential)["mode"], "sequential");
}

// The manifest's copy of a scenario (ToJson) names every key the file may set: read back as a
// scenario file, it is the same scenario, for values other than the defaults.
TEST(ScenarioConfig, TheManifestsCopyReadsBackAsTheSameScenario) {
  const ScenarioConfig config = ParseScenarioConfig(R"(
mode: sequential
control_period: 0.02
max_time: 900
stall_time: 120
faults: {youbot_grasp_failure: 0.3, youbot_drop: 0.2, baxter_grasp_failure: 0.1,
         sloppy_gesture: 0.25, misclassification: 0.05}
gestures: {attempts: 3, recognition_window: 2.5}
inspection: {camera: head_camera, width: 800, height: 800, views: 4, min_confidence: 0.6}
operator: {reaction_median: 0.4, walk_speed: 1.1, deviation: 0.2, pace: 1.2}
timing: {baxter_speed: 0.8, youbot_speed: 0.9, gripper_settle: 0.1, view_settle: 0.3}
scene: {position_noise: 0.002, orientation_noise: 0.02, dropout: 0.1, rate: 60, max_age: 0.5,
        max_wait: 3}
)",
                                                    "scenario.yaml", "");
  nlohmann::json copy = ToJson(config);
  EXPECT_EQ(copy["inspection"]["camera"], "head_camera");
  EXPECT_EQ(copy["scene"]["rate"], 60.0);
  EXPECT_EQ(copy["gestures"]["attempts"], 3);
  copy.erase("source");  // where it came from, not a key of the file
  const ScenarioConfig again = ParseScenarioConfig(copy.dump(), "manifest", "");
  nlohmann::json expected = ToJson(config), actual = ToJson(again);
  expected.erase("source");
  actual.erase("source");
  EXPECT_EQ(actual, expected);
  EXPECT_EQ(again.views, 4);
  EXPECT_DOUBLE_EQ(again.max_wait, 3.0);
}

// A scenario file that names none of the model files takes the shipped ones, the same as the
// shipped scenario file names (the gesture models were a folder, and the run failed reading it).
TEST(ScenarioConfig, AFileWithoutModelPathsTakesTheShippedModels) {
  const ScenarioConfig shipped = LoadScenarioConfig("");
  const ScenarioConfig minimal = ParseScenarioConfig("mode: sequential\n", "scenario.yaml", "");
  EXPECT_EQ(std::filesystem::path(minimal.har_models).lexically_normal(),
            std::filesystem::path(shipped.har_models).lexically_normal());
  EXPECT_EQ(std::filesystem::path(minimal.graph).lexically_normal(),
            std::filesystem::path(shipped.graph).lexically_normal());
  EXPECT_EQ(std::filesystem::path(minimal.sequential_graph).lexically_normal(),
            std::filesystem::path(shipped.sequential_graph).lexically_normal());
}

TEST(ScenarioConfig, EachModeRunsItsOwnGraph) {
  const ScenarioConfig config = LoadScenarioConfig("");
  EXPECT_EQ(config.GraphFor(PlanningMode::kConcurrent), config.graph);
  EXPECT_EQ(config.GraphFor(PlanningMode::kSequential), config.sequential_graph);
  EXPECT_NE(config.graph, config.sequential_graph);
}

// What fuzz/cell_fuzz.cc found in twin::YamlReader (issue 20), in a scenario file: a key that is
// a list threw yaml-cpp's "bad conversion" (exit 1); it is now named (twin/yaml_reader.h).
TEST(ScenarioConfig, AListAsKeyIsNamedWithFileAndLine) {
  try {
    ParseScenarioConfig("mode: concurrent\nfaults: {[youbot_drop]: 0.2}\n", "scenario.yaml", "");
    ADD_FAILURE() << "accepted a list as a key";
  } catch (const twin::ConfigError& error) {
    EXPECT_EQ(std::string(error.what()),
              "scenario.yaml:2: faults: expected a name as key (got a list, a mapping or an "
              "empty key)");
  }
}

TEST(ScenarioConfig, AnUnknownModeIsNamed) {
  try {
    ParseScenarioConfig("mode: parallel\n", "scenario.yaml", "");
    FAIL();
  } catch (const twin::ConfigError& error) {
    EXPECT_NE(
        std::string(error.what()).find("scenario.yaml:1: mode: expected concurrent or sequential"),
        std::string::npos)
        << error.what();
  }
  try {
    ModesFor("parallel", LoadScenarioConfig(""));
    FAIL();
  } catch (const twin::ConfigError& error) {
    EXPECT_NE(std::string(error.what()).find("--mode: expected concurrent, sequential or both"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace conchrc::app
