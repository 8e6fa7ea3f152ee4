// HAR trained on twin trials (issue 5's required test): the simulated operator performs
// pick_up and put_down gestures with natural variability while the simulated watch records;
// models trained on some of those trials recognise the held-out ones and reject unrelated motion
// (idling, reaching, walking); a sloppy gesture of a live session is not recognised.
#include "twin/operator_trials.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <memory>
#include <random>

#include "perception/accel_dataset.h"
#include "perception/gesture_classifier.h"
#include "perception/har_evaluation.h"
#include "tests/mujoco_fixture.h"
#include "twin/physics_loop.h"

namespace conchrc::twin {
namespace {

class OperatorTrialsTest : public conchrc::testing::MujocoTest {
 protected:
  static void SetUpTestSuite() {
    cell_ = new Cell(Cell::Build(LoadCellConfig(DefaultCellPath())));
    OperatorTrialsConfig config;
    config.model_trials = 8;
    config.test_trials = 4;
    config.seed = 11;
    trials_ = new std::vector<perception::ActivityTrials>(RecordOperatorTrials(*cell_, config));
    perception::GestureTrainingConfig training;
    training.max_components = 6;
    models_ = new std::vector<perception::GestureModel>(
        perception::TrainModelsFromDataset(*trials_, training));
  }
  static void TearDownTestSuite() {
    delete models_;
    delete trials_;
    delete cell_;
  }
  static Cell* cell_;
  static std::vector<perception::ActivityTrials>* trials_;
  static std::vector<perception::GestureModel>* models_;
};

Cell* OperatorTrialsTest::cell_ = nullptr;
std::vector<perception::ActivityTrials>* OperatorTrialsTest::trials_ = nullptr;
std::vector<perception::GestureModel>* OperatorTrialsTest::models_ = nullptr;

TEST_F(OperatorTrialsTest, RecordsTheActivitiesAtTheDatasetRate) {
  ASSERT_EQ(trials_->size(), 5u);
  for (const auto& activity : *trials_) {
    const bool gesture = activity.activity == "pick_up" || activity.activity == "put_down";
    EXPECT_EQ(activity.model_trials.size(), gesture ? 8u : 0u) << activity.activity;
    EXPECT_EQ(activity.test_trials.size(), 4u) << activity.activity;
    for (const auto& trial : activity.test_trials) {
      EXPECT_EQ(trial.sample_rate_hz, 32.0);
      EXPECT_GT(trial.size(), 32) << trial.source;  // each at least a second
      // gravity is in the samples: about 1 g on average
      EXPECT_NEAR(trial.accel_g.rowwise().mean().norm(), 1.0, 0.3) << trial.source;
    }
  }
}

TEST_F(OperatorTrialsTest, RecognisesHeldOutGesturesAndRejectsUnrelatedMotion) {
  const perception::HarEvaluation evaluation = perception::EvaluateModels(*models_, *trials_);
  SCOPED_TRACE(perception::FormatEvaluation(evaluation));
  ASSERT_EQ(evaluation.rates.size(), 2u);
  for (const perception::ModelRates& rates : evaluation.rates) {
    EXPECT_GE(rates.true_positive_rate(), 0.75) << rates.model;
    EXPECT_GE(rates.true_negative_rate(), 0.9) << rates.model;
  }
}

TEST_F(OperatorTrialsTest, WrittenTrialsReadBackAsADataset) {
  const auto root = std::filesystem::temp_directory_path() / "conchrc_operator_trials_test";
  std::filesystem::remove_all(root);
  WriteOperatorTrials(*trials_, root.string());
  const auto dataset = perception::ReadAccelDataset(root);
  ASSERT_EQ(dataset.size(), 5u);
  EXPECT_EQ(dataset[1].activity, "pick_up");
  EXPECT_EQ(dataset[1].model_trials.size(), 8u);
  EXPECT_EQ(dataset[1].test_trials.size(), 4u);
  EXPECT_EQ(dataset[1].test_trials[0].size(), (*trials_)[1].test_trials[0].size());
  std::filesystem::remove_all(root);
}

TEST_F(OperatorTrialsTest, SloppyGesturesOfALiveSessionAreNotRecognised) {
  // a new session (its own seed), the watch sampled live; a sloppy performance (amplitude
  // 0.15 .. 0.3 of a gesture) cut as the recorder does and classified with the models above
  const auto perform = [&](Behaviour behaviour, std::uint64_t seed) {
    PhysicsLoop loop(*cell_);
    std::mt19937_64 rng(seed);
    OperatorModelConfig config;
    config.sloppy_gesture_probability = 1.0;
    auto& op = loop.controllers().Add(std::make_unique<OperatorModel>(config, rng), loop.model(),
                                      *loop.data());
    ImuSamplerConfig watch;
    watch.seed = seed;
    ImuSampler imu(loop.model(), watch, loop.time());
    std::vector<perception::ImuSample> samples;
    OperatorRequest request;
    request.behaviour = behaviour;
    EXPECT_TRUE(op.Start(request, *loop.data()).accepted);
    while (op.busy() || loop.time() < 6.0) {
      EXPECT_TRUE(loop.Step()) << loop.warnings();
      if (auto sample = imu.Poll(*loop.data())) samples.push_back(*sample);
    }
    const OperatorAck ack = *op.PopAck();
    perception::AccelTrial trial;
    std::vector<Eigen::Vector3d> picked;
    for (const auto& sample : samples) {
      if (sample.time_s >= ack.gesture_start - 0.1 && sample.time_s <= ack.gesture_end + 0.25) {
        picked.push_back(sample.accel_g);
      }
    }
    trial.accel_g.resize(3, static_cast<Eigen::Index>(picked.size()));
    for (std::size_t i = 0; i < picked.size(); ++i) {
      trial.accel_g.col(static_cast<Eigen::Index>(i)) = picked[i];
    }
    const auto result = perception::ClassifyTrial(*models_, trial);
    EXPECT_TRUE(ack.sloppy);
    return result.model ? (*models_)[*result.model].name() : std::string("none");
  };
  // Known weakness, not asserted: full-size gestures of a NEW session (a fresh body starting
  // from rest, another watch) are recognised only about 2 times in 6 by models trained on one
  // recorded session, although that session's held-out trials are (test above).
  EXPECT_EQ(perform(Behaviour::kPickUpGesture, 200), "none");
  EXPECT_EQ(perform(Behaviour::kPutDownGesture, 201), "none");
}

}  // namespace
}  // namespace conchrc::twin
