#include "perception/gesture_model.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  return {TrainGestureModel("pick_up", up), TrainGestureModel("put_down", down)};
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

  EXPECT_THAT(LoadError(Replace(text, "conchrc_har_models 1", "conchrc_har_models 2")),
              ::testing::HasSubstr(":2: conchrc_har_models: expected format version 1"));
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
              ::testing::HasSubstr(":11: component: expected 21 value(s), found 22"));
  EXPECT_THAT(LoadError(Replace(text, "component ", "component -")),
              ::testing::HasSubstr(":11: component: expected a weight > 0"));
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
              ::testing::HasSubstr(":11: component: expected a positive definite covariance"));
  try {
    LoadGestureModels(TempFile("har_missing"));
    ADD_FAILURE();
  } catch (const std::invalid_argument& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("cannot open"));
  }
}

}  // namespace
}  // namespace conchrc::perception
