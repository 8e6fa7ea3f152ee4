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
