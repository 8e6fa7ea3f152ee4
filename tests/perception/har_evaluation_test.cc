#include "perception/har_evaluation.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <random>

#include "tests/perception/har_synthetic_wrist.h"

namespace conchrc::perception {
namespace {

using testing::Deg;
using testing::MakeWristTrial;
using testing::WristMotion;
using testing::WristPose;
using testing::WristSegment;
using testing::WristSignalSynthesizer;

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

// A folder laid out like the public dataset: 14 activities, of which only 7 have <activity>_MODEL
// folders. `har train DIR` trains exactly the 7; `har eval` classifies every activity's trials,
// and the 7 unmodelled activities count only as negatives (a row of the confusion matrix, no
// column, never a positive). Synthetic forearm motions, each activity its own move.
TEST(HarEvaluation, FourteenActivitiesSevenModelledAsThePublicDataset) {
  struct Activity {
    const char* name;
    WristPose move;  // added to the drawn start pose [rad]
    double shake = 0.0;
    bool modelled = false;
  };
  const std::vector<Activity> activities = {
      {"a_lift", {Deg(85), 0, 0}, 0, true},       {"b_lower", {Deg(-70), 0, 0}, 0, true},
      {"c_swing_left", {0, Deg(70), 0}, 0, true}, {"d_swing_right", {0, Deg(-70), 0}, 0, true},
      {"e_twist_in", {0, 0, Deg(90)}, 0, true},   {"f_twist_out", {0, 0, Deg(-90)}, 0, true},
      {"g_shake", {0, 0, 0}, Deg(12), true},      {"h_idle", {0, 0, 0}},
      {"i_lift_swing", {Deg(60), Deg(60), 0}},    {"j_lower_twist", {Deg(-50), 0, Deg(80)}},
      {"k_swing_twist", {0, Deg(-60), Deg(-80)}}, {"l_half_twist", {0, 0, Deg(35)}},
      {"m_lift_twist", {Deg(60), 0, Deg(-80)}},   {"n_swing_lower", {Deg(-50), Deg(60), 0}},
  };
  const std::filesystem::path root =
      std::filesystem::temp_directory_path() /
      ("har_dataset_14_" + std::to_string(reinterpret_cast<std::uintptr_t>(&root)));
  std::filesystem::remove_all(root);
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> timing(0.8, 1.2), scale(0.85, 1.15), rest(0.2, 0.5);
  const auto trial = [&](const Activity& a) {
    WristPose start = testing::RandomLowPose(rng);
    if (a.move.pitch < 0) start.pitch += Deg(75);  // the lowering moves start raised
    const double k = scale(rng);
    const WristPose target{start.pitch + k * a.move.pitch, start.yaw + k * a.move.yaw,
                           start.roll + k * a.move.roll};
    WristSegment move{target, timing(rng), a.shake, a.shake > 0 ? 3.0 * k : 0.0};
    const WristSignalSynthesizer synth(
        start, {WristSegment{start, rest(rng)}, move, WristSegment{target, rest(rng) + 0.3}});
    return synth.Sample(32.0, 0.02, rng);
  };
  constexpr int kModelTrials = 10, kTestTrials = 5;
  for (const Activity& a : activities) {
    for (int i = 0; i < kTestTrials + (a.modelled ? kModelTrials : 0); ++i) {
      char name[24];
      std::snprintf(name, sizeof name, "t%02d.txt", i);
      const bool model = a.modelled && i >= kTestTrials;
      WriteAccelTrialFile(root / (std::string(a.name) + (model ? "_MODEL" : "")) / name, trial(a));
    }
  }
  const std::vector<ActivityTrials> dataset = ReadAccelDataset(root);
  std::filesystem::remove_all(root);
  ASSERT_EQ(dataset.size(), 14u);
  GestureTrainingConfig training;
  training.max_components = 6;
  const std::vector<GestureModel> models = TrainModelsFromDataset(dataset, training);
  ASSERT_EQ(models.size(), 7u);
  for (std::size_t i = 0; i < models.size(); ++i) EXPECT_EQ(models[i].name(), activities[i].name);

  const HarEvaluation evaluation = EvaluateModels(models, dataset);
  ASSERT_EQ(evaluation.activities.size(), 14u);
  ASSERT_EQ(evaluation.models.size(), 7u);
  double tn = 0.0;  // the mean true-negative rate over the 7 models
  const std::string table = FormatEvaluation(evaluation);
  for (const ModelRates& r : evaluation.rates) {
    EXPECT_EQ(r.positives, kTestTrials) << r.model;
    EXPECT_EQ(r.negatives, 13 * kTestTrials) << r.model;  // the 6 other models' and the 7 others'
    tn += r.true_negative_rate() / 7.0;
  }
  for (std::size_t a = 0; a < evaluation.activities.size(); ++a) {
    ASSERT_EQ(evaluation.confusion[a].size(), 8u);  // 7 models and "none"
    int total = 0;
    for (const int n : evaluation.confusion[a]) total += n;
    EXPECT_EQ(total, kTestTrials) << evaluation.activities[a];
  }
  // the rates themselves are not this test's point (a forearm swing barely changes gravity, and
  // some unmodelled motions are halves of modelled ones): the pitch moves, clearly apart, are
  // recognised, and the models reject most of what is not theirs
  EXPECT_GE(evaluation.rates[0].true_positive_rate(), 0.8) << table;
  EXPECT_GE(evaluation.rates[1].true_positive_rate(), 0.8) << table;
  EXPECT_GE(tn, 0.9) << table;
  EXPECT_THAT(table, ::testing::HasSubstr("n_swing_lower"));
}

TEST(HarEvaluation, DatasetWithoutModelFoldersIsAnError) {
  ActivityTrials walk;
  walk.activity = "walk";
  EXPECT_THROW(TrainModelsFromDataset({walk}), std::invalid_argument);
}

}  // namespace
}  // namespace conchrc::perception
