// What every benchmark of `conchrc bench` measures with and reports through: a steady clock,
// this process's CPU time, progress lines on standard error, a scratch folder and small file
// helpers.
#ifndef CONCHRC_APP_BENCH_MEASUREMENT_H_
#define CONCHRC_APP_BENCH_MEASUREMENT_H_

#include <chrono>
#include <cstddef>
#include <filesystem>
#include <string>

namespace conchrc::app::bench {

using Clock = std::chrono::steady_clock;

// Wall time since `start` [s].
double Since(Clock::time_point start);

// CPU time of this process, every thread (llvmpipe rasterises on worker threads) [s].
double ProcessCpuSeconds();

// "bench: MESSAGE" on standard error.
void Progress(const std::string& message);

// A scratch folder under the system's temporary folder, created empty and removed when the
// benchmark ends, whatever happens.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

// The whole file; throws std::runtime_error naming it when it cannot be read.
std::string ReadFile(const std::filesystem::path& path);

// Writes `text` to `path`; throws std::runtime_error naming it when that fails.
void WriteFile(const std::filesystem::path& path, const std::string& text);

// The last `chars` characters of a file (a child's standard error, for failure messages),
// prefixed with "..." when cut; "" when there is no such file.
std::string Tail(const std::filesystem::path& path, std::size_t chars = 1500);

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_MEASUREMENT_H_
