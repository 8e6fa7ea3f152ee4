#include "perception/gesture_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>

#include "perception/gesture_classifier.h"
#include "tests/perception/har_synthetic_wrist.h"

namespace conchrc::perception {
namespace {

using testing::MakeWristTrial;
using testing::WristMotion;

std::filesystem::path TempFile(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         (name + "_" + std::to_string(reinterpret_cast<std::uintptr_t>(&name)) + ".har");
}

std::vector<GestureModel> TwoModels() {
  std::mt19937_64 rng(11);
  std::vector<AccelTrial> up, down;
  for (int i = 0; i < 8; ++i) up.push_back(MakeWristTrial(WristMotion::kPickUp, rng));
  for (int i = 0; i < 8; ++i) down.push_back(MakeWristTrial(WristMotion::kPutDown, rng));
  GestureTrainingConfig config;
  config.watch_bias_sd_g = 0.04;  // saved and loaded like every other number
  return {TrainGestureModel("pick_up", up, config), TrainGestureModel("put_down", down, config)};
}

std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Writes text to a file, loads it, returns the error message.
std::string LoadError(const std::string& text) {
  const auto path = TempFile("har_bad_model");
  std::ofstream(path) << text;
  std::string message = "no error";
  try {
    LoadGestureModels(path);
  } catch (const ModelFileError& error) {
    message = error.what();
  }
  std::filesystem::remove(path);
  return message;
}

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) text.replace(at, from.size(), to);
  return text;
}

TEST(GestureModelFile, SaveLoadRoundTripIsExact) {
  const std::vector<GestureModel> models = TwoModels();
  const auto path = TempFile("har_models");
  SaveGestureModels(path, models);
  const std::vector<GestureModel> loaded = LoadGestureModels(path);
  std::filesystem::remove(path);
  ASSERT_EQ(loaded.size(), 2u);
  std::mt19937_64 rng(12);
  const AccelTrial probe = MakeWristTrial(WristMotion::kPickUp, rng);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(loaded[i].name(), models[i].name());
    EXPECT_EQ(loaded[i].window_samples(), models[i].window_samples());
    EXPECT_EQ(loaded[i].threshold(), models[i].threshold());
    EXPECT_EQ(loaded[i].watch_bias_sd_g(), models[i].watch_bias_sd_g());
    EXPECT_EQ(loaded[i].filter().order, models[i].filter().order);
    ASSERT_EQ(loaded[i].gravity_gmm().components().size(),
              models[i].gravity_gmm().components().size());
    EXPECT_EQ(loaded[i].gravity_gmm().components()[0].covariance,
              models[i].gravity_gmm().components()[0].covariance);
    EXPECT_EQ(loaded[i].body_curve().mean, models[i].body_curve().mean);
  }
  // the same numbers give the same decisions.
  EXPECT_EQ(ClassifyTrial(loaded, probe).distances, ClassifyTrial(models, probe).distances);
}

TEST(GestureModelFile, InvalidFilesNameFileLineAndKey) {
  const std::vector<GestureModel> models = TwoModels();
  const auto path = TempFile("har_models_text");
  SaveGestureModels(path, models);
  const std::string text = Slurp(path);
  std::filesystem::remove(path);

  EXPECT_THAT(LoadError(Replace(text, "conchrc_har_models 2", "conchrc_har_models 3")),
              ::testing::HasSubstr(":2: conchrc_har_models: expected format version 1 or 2"));
  EXPECT_THAT(LoadError(Replace(text, "watch_bias_sd_g ", "watch_bias_sd_g -")),
              ::testing::HasSubstr(":10: watch_bias_sd_g: expected a spread of 0 or 1e-06 .. 1 g"));
  // a spread whose square underflows would make the bias estimate's gain infinite
  EXPECT_THAT(
      LoadError(Replace(text, "watch_bias_sd_g 0.040000000000000001", "watch_bias_sd_g 1e-200")),
      ::testing::HasSubstr(":10: watch_bias_sd_g: expected a spread of 0 or 1e-06 .. 1 g"));
  EXPECT_THAT(LoadError(Replace(text, "watch_bias_sd_g ", "bias ")),
              ::testing::HasSubstr(":10: watch_bias_sd_g: expected 'watch_bias_sd_g', found"));
  EXPECT_THAT(
      LoadError(Replace(text, "window_samples", "window")),
      ::testing::HasSubstr(":8: window_samples: expected 'window_samples', found 'window'"));
  EXPECT_THAT(LoadError(Replace(text, "threshold ", "threshold -")),
              ::testing::HasSubstr(":9: threshold: expected a threshold > 0"));
  EXPECT_THAT(LoadError(Replace(text, "filter_order 3", "filter_order three")),
              ::testing::HasSubstr(":5: filter_order: expected an integer >= 1, found 'three'"));
  EXPECT_THAT(LoadError(Replace(text, "filter_cutoff_hz 0.25", "filter_cutoff_hz 20")),
              ::testing::HasSubstr(":7: filter_cutoff_hz: low-pass cutoff_hz must be"));
  EXPECT_THAT(LoadError(Replace(text, "model put_down", "model pick_up")),
              ::testing::HasSubstr("model: duplicate model name 'pick_up'"));
  EXPECT_THAT(LoadError(Replace(text, "component ", "component nan ")),
              ::testing::HasSubstr(":12: component: expected 21 value(s), found 22"));
  EXPECT_THAT(LoadError(Replace(text, "component ", "component -")),
              ::testing::HasSubstr(":12: component: expected a weight > 0"));
  EXPECT_THAT(LoadError(text.substr(0, text.find("end_model"))),
              ::testing::HasSubstr("end_model: expected 'end_model', found the end of the file"));
  EXPECT_THAT(LoadError(""), ::testing::HasSubstr(":1: conchrc_har_models: expected"));

  // a covariance that is not positive definite: the time variance made negative.
  const std::size_t line = text.find("component ");
  std::istringstream fields(text.substr(line, text.find('\n', line) - line));
  std::vector<std::string> tokens;
  for (std::string t; fields >> t;) tokens.push_back(t);
  std::string broken = "component";
  for (std::size_t i = 1; i < tokens.size(); ++i) broken += " " + (i == 6 ? "-1" : tokens[i]);
  EXPECT_THAT(LoadError(Replace(text, text.substr(line, text.find('\n', line) - line), broken)),
              ::testing::HasSubstr(":12: component: expected a positive definite covariance"));
  try {
    LoadGestureModels(TempFile("har_missing"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("cannot open"));
  }
}

// Files written before the watch's bias was factored out (format 1, no watch_bias_sd_g line)
// still load, as models that factor nothing out: the distances they were thresholded with.
TEST(GestureModelFile, AFormatOneFileLoadsWithNoBiasFactoredOut) {
  const std::vector<GestureModel> models = TwoModels();
  const auto path = TempFile("har_models_v1");
  SaveGestureModels(path, models);
  std::string text = Replace(Slurp(path), "conchrc_har_models 2", "conchrc_har_models 1");
  for (std::size_t at; (at = text.find("watch_bias_sd_g ")) != std::string::npos;) {
    text.erase(at, text.find('\n', at) + 1 - at);
  }
  std::ofstream(path) << text;
  const std::vector<GestureModel> loaded = LoadGestureModels(path);
  std::filesystem::remove(path);
  ASSERT_EQ(loaded.size(), 2u);
  EXPECT_EQ(loaded[0].watch_bias_sd_g(), 0.0);
  EXPECT_EQ(loaded[0].threshold(), models[0].threshold());
}

// Performances of one gesture from one ready pose, as consistent as the twin's operator's: one
// motion, each performance with its own sensor noise (0.01 g) and a small difference of the
// wrist's angles (a 0.01 g offset per axis).
std::vector<AccelTrial> ConsistentPerformances(const AccelTrial& motion, int count,
                                               std::mt19937_64& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<AccelTrial> trials;
  for (int i = 0; i < count; ++i) {
    AccelTrial trial = motion;
    const Eigen::Vector3d offset(noise(rng), noise(rng), noise(rng));
    for (Eigen::Index k = 0; k < trial.accel_g.cols(); ++k) {
      for (int axis = 0; axis < 3; ++axis) trial.accel_g(axis, k) += offset[axis] + noise(rng);
    }
    trials.push_back(trial);
  }
  return trials;
}

// Every watch has its own constant accelerometer bias. A model that factors it out gives a
// gesture seen through a watch biased by 0.05 g on two axes (2.5 times the twin's spread, about
// a datasheet's zero-g offset) nearly the distance of the same gesture seen unbiased, under its
// threshold; a model that does not is pushed over its threshold by it (issue 17: on the twin a
// third of a session's gestures were missed for this).
TEST(GestureModelBias, AWatchsConstantBiasIsFactoredOutOfTheDistance) {
  std::mt19937_64 rng(21);
  const AccelTrial motion = MakeWristTrial(WristMotion::kPickUp, rng, 32.0, 0.0);
  const std::vector<AccelTrial> training = ConsistentPerformances(motion, 12, rng);
  GestureTrainingConfig config;
  config.max_components = 6;  // the test's one motion needs few; fewer to try is quicker
  config.watch_bias_sd_g = 0.04;
  GestureTrainingConfig plain = config;
  plain.watch_bias_sd_g = 0.0;
  const GestureModel factoring = TrainGestureModel("pick_up", training, config);
  const GestureModel ignoring = TrainGestureModel("pick_up", training, plain);
  ASSERT_GT(factoring.watch_bias_sd_g(), 0.0);
  const Eigen::Vector3d bias(0.05, -0.05, 0.0);
  for (const AccelTrial& probe : ConsistentPerformances(motion, 4, rng)) {
    AccelTrial biased = probe;
    biased.accel_g.colwise() += bias;
    SCOPED_TRACE(::testing::Message()
                 << "factoring: " << factoring.TrialDistance(probe) << " -> "
                 << factoring.TrialDistance(biased) << " (threshold " << factoring.threshold()
                 << "); ignoring: " << ignoring.TrialDistance(probe) << " -> "
                 << ignoring.TrialDistance(biased) << " (threshold " << ignoring.threshold()
                 << ")");
    EXPECT_LT(factoring.TrialDistance(biased), factoring.threshold());
    EXPECT_LT(factoring.TrialDistance(biased), 1.2 * factoring.TrialDistance(probe));
    EXPECT_GT(ignoring.TrialDistance(biased), ignoring.threshold());
  }
}

// A different motion is not turned into the gesture by the offset the model allows: idling and
// a twist of the wrist stay over the threshold of a model that factors the bias out.
TEST(GestureModelBias, FactoringTheBiasOutDoesNotAcceptOtherMotions) {
  std::mt19937_64 rng(23);
  std::vector<AccelTrial> up;
  for (int i = 0; i < 12; ++i) up.push_back(MakeWristTrial(WristMotion::kPickUp, rng));
  GestureTrainingConfig config;
  config.watch_bias_sd_g = 0.04;
  const GestureModel model = TrainGestureModel("pick_up", up, config);
  for (const WristMotion other : {WristMotion::kIdle, WristMotion::kWristTwist,
                                  WristMotion::kPutDown, WristMotion::kLateralSwing}) {
    for (int i = 0; i < 4; ++i) {
      EXPECT_GT(model.TrialDistance(MakeWristTrial(other, rng)), model.threshold())
          << WristMotionName(other);
    }
  }
}

}  // namespace
}  // namespace conchrc::perception
