#include "perception/har_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "tests/perception/har_synthetic_wrist.h"

namespace conchrc::perception {
namespace {

using testing::MakeWristTrial;
using testing::WristMotion;

// The whole `har train` / `har eval` path on a dataset folder written in the public format (so
// quantised to its 0.048 g steps): model folders for the two gestures, held-out trials of both
// and of four unrelated motions that no model may claim.
TEST(HarEvaluation, DatasetFolderEndToEnd) {
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() /
      ("har_dataset_e2e_" + std::to_string(reinterpret_cast<std::uintptr_t>(&root)));
  std::filesystem::remove_all(root);
  std::mt19937_64 rng(31);
  const auto write = [&](WristMotion motion, const std::string& folder, int count) {
    for (int i = 0; i < count; ++i) {
      // (snprintf: g++ 12 warns falsely (-Wrestrict) on "t" + std::to_string(i) at -O3.)
      char name[24];
      std::snprintf(name, sizeof name, "t%d.txt", i);
      WriteAccelTrialFile(root / folder / name, MakeWristTrial(motion, rng));
    }
  };
  write(WristMotion::kPickUp, "pick_up_MODEL", 15);
  write(WristMotion::kPutDown, "put_down_MODEL", 15);
  write(WristMotion::kPickUp, "pick_up", 20);
  write(WristMotion::kPutDown, "put_down", 20);
  for (const WristMotion m : {WristMotion::kIdle, WristMotion::kLateralSwing,
                              WristMotion::kWristTwist, WristMotion::kShake}) {
    write(m, testing::WristMotionName(m), 8);
  }
  const std::vector<ActivityTrials> dataset = ReadAccelDataset(root);
  std::filesystem::remove_all(root);
  ASSERT_EQ(dataset.size(), 6u);
  // t0 .. t14 of pick_up share names with model trials and are held out: 5 test trials remain.
  EXPECT_EQ(dataset[2].activity, "pick_up");  // activities sorted by name
  EXPECT_EQ(dataset[2].model_trials.size(), 15u);
  EXPECT_EQ(dataset[2].test_trials.size(), 5u);

  const std::vector<GestureModel> models = TrainModelsFromDataset(dataset);
  ASSERT_EQ(models.size(), 2u);
  EXPECT_EQ(models[0].name(), "pick_up");
  const HarEvaluation evaluation = EvaluateModels(models, dataset);
  ASSERT_EQ(evaluation.activities.size(), 6u);
  ASSERT_EQ(evaluation.rates.size(), 2u);
  const std::string table = FormatEvaluation(evaluation);
  // an idle arm held raised can pass for the start of put_down (the time-indexed model's
  // covariance is broad where the gesture's timing varies): a few false positives are expected.
  for (const ModelRates& r : evaluation.rates) {
    EXPECT_EQ(r.positives, 5) << r.model;
    EXPECT_EQ(r.negatives, 5 + 32) << r.model;
    EXPECT_GE(r.true_positive_rate(), 0.8) << r.model << '\n' << table;
    EXPECT_GE(r.true_negative_rate(), 0.9) << r.model << '\n' << table;
  }
  EXPECT_THAT(table, ::testing::HasSubstr("confusion matrix"));
  EXPECT_THAT(table, ::testing::HasSubstr("lateral_swing"));
}

TEST(HarEvaluation, DatasetWithoutModelFoldersIsAnError) {
  ActivityTrials walk;
  walk.activity = "walk";
  EXPECT_THROW(TrainModelsFromDataset({walk}), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::perception
