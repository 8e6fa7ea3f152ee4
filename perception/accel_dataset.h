// The public wrist-accelerometer dataset format for activities of daily living (Bruno,
// Mastrogiovanni, Sgorbissa et al.), which HAR trains from and the twin records its operator in:
//   <root>/<Activity>/<trial>.txt          trials of an activity
//   <root>/<Activity>_MODEL/<trial>.txt    the trials a model of <Activity> is trained from
// One trial per file, one sample per line: three integers 0..63 (x y z, separated by blanks),
// coding -1.5 g .. +1.5 g linearly (a = -1.5 + 3 v / 63), sampled at 32 Hz. Blank lines are
// ignored. Any other line (a value out of 0..63, a non-integer, two or four values) is an error.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "perception/imu_trial.h"

namespace conchrc::perception {

inline constexpr double kDatasetSampleRateHz = 32.0;
inline constexpr int kDatasetMaxCode = 63;
inline constexpr double kDatasetRangeG = 1.5;  // codes span -1.5 g .. +1.5 g

// A dataset file or folder that cannot be read; the message names the file and line.
class AccelDatasetError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

double DecodeAccel(int code);
// The nearest code; values beyond +-1.5 g saturate at 0 or 63, as the watch's sensor does.
int EncodeAccel(double accel_g);

// Reads one trial file (sample rate 32 Hz, source = the path). Throws AccelDatasetError
// "path:line: ..." for a bad line, "path: ..." for an unreadable or empty file.
AccelTrial ReadAccelTrialFile(const std::filesystem::path& path);

// Writes one trial file (creating its folder). Requires a 32 Hz trial; throws AccelDatasetError
// otherwise or if the file cannot be written (then no file is left behind).
void WriteAccelTrialFile(const std::filesystem::path& path, const AccelTrial& trial);

struct ActivityTrials {
  std::string activity;
  std::vector<AccelTrial> model_trials;  // from <Activity>_MODEL
  // from <Activity>, excluding files whose name is also in <Activity>_MODEL (in the public
  // dataset the model folders hold copies of some trials): these are held out for evaluation.
  std::vector<AccelTrial> test_trials;
};

// Reads every activity folder of a dataset root, sorted by activity name; files (*.txt, not
// hidden) sorted by name. Other files at the root (a manual, scripts) are ignored. Throws
// AccelDatasetError if root is not a folder or holds no activity folder.
std::vector<ActivityTrials> ReadAccelDataset(const std::filesystem::path& root);

}  // namespace conchrc::perception
