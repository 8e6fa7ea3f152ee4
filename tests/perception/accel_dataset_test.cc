#include "perception/accel_dataset.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "tests/perception/har_synthetic_wrist.h"

namespace conchrc::perception {
namespace {

const std::filesystem::path kData = std::filesystem::path(CONCHRC_TEST_DATA_DIR) / "perception/har";

// The message of the AccelDatasetError thrown by reading path.
std::string ReadError(const std::filesystem::path& path) {
  try {
    ReadAccelTrialFile(path);
  } catch (const AccelDatasetError& error) {
    return error.what();
  }
  return "no error";
}

class TempDir {
 public:
  explicit TempDir(const std::string& name)
      : path_(std::filesystem::temp_directory_path() /
              (name + "_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
               "_" + std::to_string(reinterpret_cast<std::uintptr_t>(this)))) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempDir() { std::filesystem::remove_all(path_); }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

TEST(AccelDataset, CodesMapLinearlyOntoPlusMinusOnePointFiveG) {
  EXPECT_DOUBLE_EQ(DecodeAccel(0), -1.5);
  EXPECT_DOUBLE_EQ(DecodeAccel(63), 1.5);
  EXPECT_NEAR(DecodeAccel(42), 0.5, 1e-12);
  for (int code = 0; code <= 63; ++code) EXPECT_EQ(EncodeAccel(DecodeAccel(code)), code);
  EXPECT_EQ(EncodeAccel(-3.0), 0);  // saturates like the sensor
  EXPECT_EQ(EncodeAccel(2.0), 63);
}

TEST(AccelDataset, ReadsATrialFile) {
  const AccelTrial trial = ReadAccelTrialFile(kData / "good_trial.txt");
  EXPECT_EQ(trial.sample_rate_hz, 32.0);
  ASSERT_EQ(trial.size(), 3);
  EXPECT_NEAR(trial.accel_g(2, 0), DecodeAccel(52), 1e-12);
  EXPECT_NEAR(trial.accel_g(1, 1), DecodeAccel(30), 1e-12);
  EXPECT_THAT(trial.source, ::testing::EndsWith("good_trial.txt"));
}

TEST(AccelDataset, ValueOutOfRangeNamesFileAndLine) {
  EXPECT_THAT(ReadError(kData / "bad/out_of_range.txt"),
              ::testing::AllOf(::testing::HasSubstr("out_of_range.txt:3:"),
                               ::testing::HasSubstr("64 out of 0..63")));
  EXPECT_THAT(ReadError(kData / "bad/negative.txt"),
              ::testing::HasSubstr("negative.txt:2: value -1 out of 0..63"));
}

TEST(AccelDataset, RaggedLineNamesFileAndLine) {
  EXPECT_THAT(ReadError(kData / "bad/ragged.txt"),
              ::testing::HasSubstr("ragged.txt:4: expected 3 values (x y z), found 2"));
  EXPECT_THAT(ReadError(kData / "bad/four_values.txt"),
              ::testing::HasSubstr("four_values.txt:2: expected 3 values (x y z), found 4"));
  EXPECT_THAT(ReadError(kData / "bad/not_integer.txt"),
              ::testing::HasSubstr("not_integer.txt:2: expected an integer 0..63, found 'x'"));
  EXPECT_THAT(ReadError(kData / "bad/empty.txt"), ::testing::HasSubstr("no samples"));
  EXPECT_THAT(ReadError(kData / "missing.txt"), ::testing::HasSubstr("cannot open"));
}

TEST(AccelDataset, ErrorsAreInvalidArgument) {
  EXPECT_THROW(ReadAccelTrialFile(kData / "bad/ragged.txt"), std::invalid_argument);
}

TEST(AccelDataset, WriterRoundTripsWithinQuantisation) {
  const TempDir dir("har_writer");
  std::mt19937_64 rng(3);
  AccelTrial trial = testing::MakeWristTrial(testing::WristMotion::kPickUp, rng);
  const auto path = dir.path() / "pick_up_MODEL" / "trial-01.txt";
  WriteAccelTrialFile(path, trial);
  const AccelTrial back = ReadAccelTrialFile(path);
  ASSERT_EQ(back.size(), trial.size());
  // half a code step: 3 g / 63 / 2.
  EXPECT_LE((back.accel_g - trial.accel_g).cwiseAbs().maxCoeff(), 1.5 / 63.0 + 1e-12);
  EXPECT_FALSE(std::filesystem::exists(path.string() + ".tmp"));

  trial.sample_rate_hz = 50.0;
  EXPECT_THROW(WriteAccelTrialFile(dir.path() / "x.txt", trial), AccelDatasetError);
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "x.txt"));
}

TEST(AccelDataset, ReadsActivityFoldersAndHoldsModelTrialsOut) {
  const TempDir dir("har_dataset");
  std::mt19937_64 rng(4);
  const auto write = [&](const std::string& folder, const std::string& name) {
    WriteAccelTrialFile(dir.path() / folder / name,
                        testing::MakeWristTrial(testing::WristMotion::kPickUp, rng));
  };
  write("Pick_up_MODEL", "a.txt");
  write("Pick_up_MODEL", "b.txt");
  write("Pick_up", "a.txt");  // a copy of a model trial: not a test trial
  write("Pick_up", "c.txt");
  write("Walk", "w.txt");
  std::ofstream(dir.path() / "MANUAL.txt") << "ignored\n";
  std::ofstream(dir.path() / "Walk" / "notes.md") << "ignored\n";

  const std::vector<ActivityTrials> dataset = ReadAccelDataset(dir.path());
  ASSERT_EQ(dataset.size(), 2u);
  EXPECT_EQ(dataset[0].activity, "Pick_up");
  EXPECT_EQ(dataset[0].model_trials.size(), 2u);
  ASSERT_EQ(dataset[0].test_trials.size(), 1u);
  EXPECT_THAT(dataset[0].test_trials[0].source, ::testing::EndsWith("c.txt"));
  EXPECT_EQ(dataset[1].activity, "Walk");
  EXPECT_TRUE(dataset[1].model_trials.empty());
  EXPECT_EQ(dataset[1].test_trials.size(), 1u);

  // one bad file anywhere is an error naming it.
  std::ofstream(dir.path() / "Walk" / "bad.txt") << "1 2 3\n1 2\n";
  try {
    ReadAccelDataset(dir.path());
    ADD_FAILURE() << "expected an error";
  } catch (const AccelDatasetError& error) {
    EXPECT_THAT(error.what(), ::testing::HasSubstr("bad.txt:2:"));
  }
  EXPECT_THROW(ReadAccelDataset(dir.path() / "none"), AccelDatasetError);
}

}  // namespace
}  // namespace conchrc::perception
