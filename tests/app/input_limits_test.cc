// Inputs that crashed or exhausted memory (issue 20): a HAR model asking for a 2e9-sample window,
// huge or non-regular trial files, a symlink loop as the dataset. Each is a clear bad-input error
// naming the file.
#include <filesystem>
#include <fstream>
#include <string>

#include "gtest/gtest.h"
#include "perception/accel_dataset.h"
#include "perception/gesture_model.h"
#include "temp_folder.h"

namespace conchrc::perception {
namespace {

namespace fs = std::filesystem;
using testing::ReadFile;
using testing::TempFolder;

template <typename Error, typename F>
std::string ErrorOf(F read) {
  try {
    read();
  } catch (const Error& error) {
    return error.what();
  }
  return "";
}

TEST(InputLimits, AHarModelWindowOfTwoBillionSamplesIsRefused) {
  TempFolder temp;
  std::string text = ReadFile(CONCHRC_MODELS_DIR "/har/gestures.txt");
  const std::size_t at = text.find("window_samples ");
  ASSERT_NE(at, std::string::npos);
  text.replace(at, text.find('\n', at) - at, "window_samples 2000000000");
  std::ofstream(temp / "big.txt") << text;
  const std::string message = ErrorOf<ModelFileError>([&] { LoadGestureModels(temp / "big.txt"); });
  EXPECT_NE(message.find("window_samples: expected at most 100000"), std::string::npos) << message;
  EXPECT_NE(message.find((temp / "big.txt").string()), std::string::npos) << message;
}

TEST(InputLimits, HugeAndNonRegularTrialFilesAreRefused) {
  TempFolder temp;
  { std::ofstream(temp / "huge.txt") << "0 0 0\n"; }
  fs::resize_file(temp / "huge.txt", 100u << 20);  // sparse: 100 MB without writing them
  const std::string huge =
      ErrorOf<AccelDatasetError>([&] { ReadAccelTrialFile(temp / "huge.txt"); });
  EXPECT_NE(huge.find("larger than 16 MiB"), std::string::npos) << huge;
  const std::string device = ErrorOf<AccelDatasetError>([] { ReadAccelTrialFile("/dev/zero"); });
  EXPECT_NE(device.find("/dev/zero: cannot open the trial file"), std::string::npos) << device;
}

TEST(InputLimits, ASymlinkLoopAsTheDatasetNamesThePath) {
  TempFolder temp;
  fs::create_symlink(temp / "b", temp / "a");
  fs::create_symlink(temp / "a", temp / "b");
  const std::string message = ErrorOf<AccelDatasetError>([&] { ReadAccelDataset(temp / "a"); });
  EXPECT_NE(message.find((temp / "a").string()), std::string::npos) << message;
  // and a loop inside the dataset, as an activity folder
  fs::create_directories(temp / "set" / "walk");
  std::ofstream(temp / "set" / "walk" / "t.txt") << "0 0 0\n";
  fs::create_symlink(temp / "set" / "loop", temp / "set" / "loop");
  EXPECT_NO_FATAL_FAILURE(ErrorOf<AccelDatasetError>([&] { ReadAccelDataset(temp / "set"); }));
}

}  // namespace
}  // namespace conchrc::perception
