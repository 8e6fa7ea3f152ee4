#include "perception/accel_dataset.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "perception/output_file.h"

namespace conchrc::perception {
namespace {

constexpr std::string_view kModelSuffix = "_MODEL";

// [bytes] a trial file's largest size: 16 MiB of "x y z" lines are over a million samples, hours
// at the dataset's 32 Hz
constexpr std::uintmax_t kMaxTrialFileBytes = 16u << 20;

[[noreturn]] void Fail(const std::filesystem::path& path, int line, const std::string& what) {
  std::ostringstream message;
  message << path.string();
  if (line > 0) message << ':' << line;
  message << ": " << what;
  throw AccelDatasetError(message.str());
}

std::vector<std::filesystem::path> TrialFiles(const std::filesystem::path& folder) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && !name.starts_with('.') && entry.path().extension() == ".txt") {
      files.push_back(entry.path());
    }
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

double DecodeAccel(int code) {
  return -kDatasetRangeG + 2.0 * kDatasetRangeG * code / kDatasetMaxCode;
}

int EncodeAccel(double accel_g) {
  const double code =
      std::round((accel_g + kDatasetRangeG) * kDatasetMaxCode / (2.0 * kDatasetRangeG));
  return static_cast<int>(std::clamp(code, 0.0, static_cast<double>(kDatasetMaxCode)));
}

AccelTrial ReadAccelTrialFile(const std::filesystem::path& path) {
  // a device, FIFO or huge file is no trial (a 100 MB one ended in bad_alloc, issue 20)
  std::error_code status_error;
  if (!std::filesystem::is_regular_file(path, status_error)) {
    Fail(path, 0,
         "cannot open the trial file (" +
             (status_error ? status_error.message() : "not a regular file") + ")");
  }
  if (std::filesystem::file_size(path, status_error) > kMaxTrialFileBytes) {
    Fail(path, 0,
         "the trial file is larger than " + std::to_string(kMaxTrialFileBytes >> 20) + " MiB");
  }
  std::ifstream in(path);
  if (!in) Fail(path, 0, "cannot open the trial file");
  std::vector<Eigen::Vector3d> samples;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    std::vector<std::string_view> tokens;
    std::size_t i = 0;
    while (i < line.size()) {
      while (i < line.size() && std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      const std::size_t start = i;
      while (i < line.size() && !std::isspace(static_cast<unsigned char>(line[i]))) ++i;
      if (i > start) tokens.emplace_back(line.data() + start, i - start);
    }
    if (tokens.empty()) continue;
    if (tokens.size() != 3) {
      Fail(path, number, "expected 3 values (x y z), found " + std::to_string(tokens.size()));
    }
    Eigen::Vector3d sample;
    for (int axis = 0; axis < 3; ++axis) {
      const std::string_view token = tokens[static_cast<std::size_t>(axis)];
      int code = 0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), code);
      if (error != std::errc() || end != token.data() + token.size()) {
        Fail(path, number, "expected an integer 0..63, found '" + std::string(token) + "'");
      }
      if (code < 0 || code > kDatasetMaxCode) {
        Fail(path, number, "value " + std::to_string(code) + " out of 0..63");
      }
      sample[axis] = DecodeAccel(code);
    }
    samples.push_back(sample);
  }
  if (in.bad()) Fail(path, number, "read error");
  if (samples.empty()) Fail(path, 0, "the trial file has no samples");
  AccelTrial trial;
  trial.sample_rate_hz = kDatasetSampleRateHz;
  trial.source = path.string();
  trial.accel_g.resize(3, static_cast<Eigen::Index>(samples.size()));
  for (std::size_t k = 0; k < samples.size(); ++k) {
    trial.accel_g.col(static_cast<Eigen::Index>(k)) = samples[k];
  }
  return trial;
}

void WriteAccelTrialFile(const std::filesystem::path& path, const AccelTrial& trial) {
  if (std::abs(trial.sample_rate_hz - kDatasetSampleRateHz) > 1e-9) {
    Fail(path, 0,
         "the dataset format is 32 Hz, the trial is sampled at " +
             std::to_string(trial.sample_rate_hz) + " Hz");
  }
  if (trial.size() < 1) Fail(path, 0, "refusing to write a trial with no samples");
  std::ostringstream out;
  for (Eigen::Index k = 0; k < trial.size(); ++k) {
    out << EncodeAccel(trial.accel_g(0, k)) << ' ' << EncodeAccel(trial.accel_g(1, k)) << ' '
        << EncodeAccel(trial.accel_g(2, k)) << '\n';
  }
  // all or nothing, every write checked, never over a device or folder
  try {
    WriteFileAtomically(path, out.str(), /*create_folders=*/true);
  } catch (const OutputFileError& error) {
    Fail(path, 0, std::string("cannot write the trial file: ") + error.what());
  }
}

namespace {

std::vector<ActivityTrials> ReadDataset(const std::filesystem::path& root) {
  if (!std::filesystem::is_directory(root)) Fail(root, 0, "not a dataset folder");
  std::map<std::string, ActivityTrials> activities;
  std::map<std::string, std::set<std::string>> model_names;
  for (const auto& entry : std::filesystem::directory_iterator(root)) {
    if (!entry.is_directory()) continue;
    std::string name = entry.path().filename().string();
    if (name.starts_with('.')) continue;
    const bool is_model = name.size() > kModelSuffix.size() && name.ends_with(kModelSuffix);
    if (is_model) name.resize(name.size() - kModelSuffix.size());
    ActivityTrials& activity = activities[name];
    activity.activity = name;
    for (const std::filesystem::path& file : TrialFiles(entry.path())) {
      AccelTrial trial = ReadAccelTrialFile(file);
      if (is_model) {
        model_names[name].insert(file.filename().string());
        activity.model_trials.push_back(std::move(trial));
      } else {
        activity.test_trials.push_back(std::move(trial));
      }
    }
  }
  if (activities.empty()) Fail(root, 0, "no activity folder in the dataset");
  std::vector<ActivityTrials> out;
  for (auto& [name, activity] : activities) {
    const std::set<std::string>& used = model_names[name];
    std::erase_if(activity.test_trials, [&used](const AccelTrial& t) {
      return used.contains(std::filesystem::path(t.source).filename().string());
    });
    out.push_back(std::move(activity));
  }
  return out;
}

}  // namespace

std::vector<ActivityTrials> ReadAccelDataset(const std::filesystem::path& root) {
  // a symlink loop or an unreadable folder is bad input naming the path, not "internal error"
  try {
    return ReadDataset(root);
  } catch (const std::filesystem::filesystem_error& error) {
    Fail(error.path1().empty() ? root : error.path1(), 0,
         "cannot read the dataset: " + error.code().message());
  }
}

}  // namespace conchrc::perception
