// The look-alike twin trials (app/evaluation/lookalike_trials.h) told apart at the rates
// docs/benchmarks.md reports: models trained on sessions 1-4 (`conchrc har record --activities
// lookalike --trials 8 --test-trials 0 --sessions 4 --seed 1`, then `conchrc har train`), the
// held-out trials of sessions 50-52 (`... --trials 0 --test-trials 5 --sessions 3 --seed 50`),
// both under tests/data/perception/har. 7 activities modelled, 6 only negatives; 15 trials per
// activity. Each count may fall short of the reported one by one trial (the margin).
#include <gtest/gtest.h>

#include <map>
#include <string>

#include "perception/accel_dataset.h"
#include "perception/gesture_model.h"
#include "perception/har_evaluation.h"

namespace conchrc::perception {
namespace {

class HarLookalikeTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    models_ = new std::vector<GestureModel>(
        LoadGestureModels(CONCHRC_TEST_DATA_DIR "/perception/har/lookalike_models.txt"));
    dataset_ = new std::vector<ActivityTrials>(
        ReadAccelDataset(CONCHRC_TEST_DATA_DIR "/perception/har/lookalike"));
  }
  static void TearDownTestSuite() {
    delete models_;
    delete dataset_;
  }
  // confusion[activity][recognised as, or "none"]
  static std::map<std::string, std::map<std::string, int>> Confusion(const HarEvaluation& e) {
    std::map<std::string, std::map<std::string, int>> out;
    for (std::size_t a = 0; a < e.activities.size(); ++a) {
      for (std::size_t c = 0; c < e.confusion[a].size(); ++c) {
        out[e.activities[a]][c < e.models.size() ? e.models[c] : "none"] = e.confusion[a][c];
      }
    }
    return out;
  }
  static std::vector<GestureModel>* models_;
  static std::vector<ActivityTrials>* dataset_;
};

std::vector<GestureModel>* HarLookalikeTest::models_ = nullptr;
std::vector<ActivityTrials>* HarLookalikeTest::dataset_ = nullptr;

TEST_F(HarLookalikeTest, EveryModelRecognisesItsOwnAndRejectsTheOthersAtTheReportedRates) {
  ASSERT_EQ(models_->size(), 7u);
  ASSERT_EQ(dataset_->size(), 13u);
  const HarEvaluation evaluation = EvaluateModels(*models_, *dataset_);
  const std::string table = FormatEvaluation(evaluation);
  // reported (docs/benchmarks.md): true positives of 15, true negatives of 180
  const std::map<std::string, std::pair<int, int>> reported = {
      {"drink", {13, 180}},    {"get_up", {14, 180}}, {"pour", {15, 180}}, {"sit_down", {12, 180}},
      {"stand_up", {13, 180}}, {"step", {13, 160}},   {"walk", {11, 180}}};
  for (const ModelRates& r : evaluation.rates) {
    ASSERT_EQ(r.positives, 15) << r.model;
    ASSERT_EQ(r.negatives, 180) << r.model;
    const auto& [tp, tn] = reported.at(r.model);
    EXPECT_GE(r.true_positives, tp - 1) << r.model << '\n' << table;
    EXPECT_GE(r.true_negatives, tn - 1) << r.model << '\n' << table;
  }
}

TEST_F(HarLookalikeTest, TheLookAlikePairsAreNotTakenForEachOther) {
  auto confusion = Confusion(EvaluateModels(*models_, *dataset_));
  // rising from a chair and from the low bed-like seat, sitting down and lying down onto it
  EXPECT_EQ(confusion["stand_up"]["get_up"], 0);
  EXPECT_EQ(confusion["get_up"]["stand_up"], 0);
  EXPECT_EQ(confusion["lie_down"]["sit_down"], 0);
  EXPECT_EQ(confusion["sit_down"]["stand_up"] + confusion["stand_up"]["sit_down"], 0);
  // a reach held is not a pour; a walk is a step at most once (reported: 1), a step never a walk
  EXPECT_EQ(confusion["reach"]["pour"], 0);
  EXPECT_LE(confusion["walk"]["step"], 2);
  EXPECT_LE(confusion["step"]["walk"], 1);
}

}  // namespace
}  // namespace conchrc::perception
