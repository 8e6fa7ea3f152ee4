// `conchrc har train`, `har record` and `har live` refuse bad options at parse time (issue 20):
// exit 2, a short message naming the option and its value, and no model file or dataset folder
// written. The real binary runs, as a user would call it.
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "gtest/gtest.h"
#include "temp_folder.h"
#include "tests/child_process.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using testing::ChildOutcome;
using testing::RunConchrc;
using testing::TempFolder;

using Cases = std::vector<std::pair<std::string, std::string>>;

// A small recorded dataset, so a refused option is the only thing wrong with the call.
class HarCli : public ::testing::Test {
 protected:
  void SetUp() override {
    const ChildOutcome recorded =
        RunConchrc({"har", "record", "--out", (temp_ / "set").string(), "--trials", "3",
                    "--test-trials", "1", "--sessions", "1"},
                   temp_ / "log");
    ASSERT_EQ(recorded.code, 0) << recorded.output;
  }
  TempFolder temp_;
};

TEST_F(HarCli, BadTrainOptionsAreRefusedByNameBeforeTheDatasetIsRead) {
  const Cases cases = {{"--max-components", "0"},      {"--max-components", "2.5"},
                       {"--max-components", "-1"},     {"--window-quantile", "0"},
                       {"--window-quantile", "1.5"},   {"--window-quantile", "nan"},
                       {"--threshold-quantile", "0"},  {"--threshold-quantile", "inf"},
                       {"--threshold-margin", "0.99"}, {"--threshold-margin", "x"},
                       {"--watch-bias-sd", "-0.1"},    {"--watch-bias-sd", "1e-7"},
                       {"--watch-bias-sd", "2"},       {"--seed", "-1"},
                       {"--margin", "-0.1"},           {"--margin", "nan"},
                       {"--compare", "sideways"}};
  const fs::path model = temp_ / "models.txt";
  for (const auto& [option, value] : cases) {
    const ChildOutcome outcome = RunConchrc(
        {"har", "train", (temp_ / "set").string(), "--out", model.string(), option, value},
        temp_ / "log");
    EXPECT_EQ(outcome.code, 2) << option << " " << value << ": " << outcome.output;
    EXPECT_NE(outcome.output.find(option), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find(value), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 200u) << outcome.output;
    EXPECT_FALSE(fs::exists(model)) << option << " " << value;
  }
  // the bounds themselves are valid, as GestureTrainingConfig accepts them
  const ChildOutcome trained = RunConchrc(
      {"har", "train", (temp_ / "set").string(), "--out", model.string(), "--max-components", "2",
       "--window-quantile", "1", "--threshold-quantile", "1", "--threshold-margin", "1",
       "--watch-bias-sd", "1e-6", "--margin", "0", "--seed", "3"},
      temp_ / "log");
  EXPECT_EQ(trained.code, 0) << trained.output;
  EXPECT_TRUE(fs::exists(model));
}

TEST_F(HarCli, BadRecordOptionsAreRefusedByNameBeforeAnythingIsWritten) {
  const Cases cases = {{"--trials", "-1"},  {"--trials", "3.5"},   {"--test-trials", "-2"},
                       {"--sessions", "0"}, {"--sessions", "1.5"}, {"--seed", "-1"},
                       {"--seed", "one"},   {"--noise", "-0.01"},  {"--noise", "inf"}};
  const fs::path out = temp_ / "new";
  for (const auto& [option, value] : cases) {
    const ChildOutcome outcome =
        RunConchrc({"har", "record", "--out", out.string(), option, value}, temp_ / "log");
    EXPECT_EQ(outcome.code, 2) << option << " " << value << ": " << outcome.output;
    EXPECT_NE(outcome.output.find(option), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find(value), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 200u) << outcome.output;
    EXPECT_FALSE(fs::exists(out)) << option << " " << value;
    EXPECT_FALSE(fs::exists(out.string() + ".partial")) << option << " " << value;
  }
  // a look-alike recording of held-out sessions only still takes --trials 0
  const ChildOutcome recorded = RunConchrc({"har", "record", "--out", out.string(), "--activities",
                                            "lookalike", "--trials", "0", "--test-trials", "1"},
                                           temp_ / "log");
  EXPECT_EQ(recorded.code, 0) << recorded.output;
  EXPECT_TRUE(fs::is_directory(out));
}

// `har live` checks its options when parsed too: nothing is loaded or run for a bad one (the
// models file named does not even exist).
TEST_F(HarCli, BadLiveOptionsAreRefusedByNameBeforeTheModelsAreRead) {
  const Cases cases = {{"--rounds", "0"},    {"--rounds", "2.5"}, {"--seed", "-1"},
                       {"--sloppy", "1.5"},  {"--sloppy", "nan"}, {"--compare", "nearest"},
                       {"--margin", "-0.1"}, {"--margin", "inf"}};
  const std::string models = (temp_ / "no_such_models.txt").string();
  for (const auto& [option, value] : cases) {
    const ChildOutcome outcome = RunConchrc({"har", "live", models, option, value}, temp_ / "log");
    EXPECT_EQ(outcome.code, 2) << option << " " << value << ": " << outcome.output;
    EXPECT_NE(outcome.output.find(option), std::string::npos) << outcome.output;
    EXPECT_NE(outcome.output.find(value), std::string::npos) << outcome.output;
    EXPECT_EQ(outcome.output.find("no_such_models"), std::string::npos) << outcome.output;
  }
}

}  // namespace
}  // namespace conchrc::app
