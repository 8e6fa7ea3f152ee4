#include "app/batch.h"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "app/cli_checks.h"
#include "app/merge_command.h"
#include "app/report/manifest.h"
#include "app/report/run_folder.h"
#include "app/report/table_one.h"
#include "app/signals.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Bounds of a batch: the runs a summary can list, the child processes a machine can hold (and
// app/signals.h can forward a second signal to).
constexpr int kMaxRuns = 1'000'000;
constexpr int kMaxJobs = 1024;

// Parses a whole string as a decimal int; false on anything else.
bool ParseInt(std::string_view text, int* value) {
  if (text.empty()) return false;
  const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), *value);
  return error == std::errc() && end == text.data() + text.size();
}

json BatchJson(const BatchOptions& options, const std::vector<std::uint64_t>& seeds) {
  return {{"first_seed", options.seed},
          {"runs", options.runs},
          {"shard", options.shard.empty() ? json() : json(options.shard)},
          {"jobs", options.jobs},
          {"seeds", seeds}};
}

// The last non-empty line of a child's log, for the error message.
std::string LastLine(const fs::path& log) {
  std::ifstream in(log);
  std::string line;
  std::string last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return last;
}

struct Child {
  std::uint64_t seed;
  fs::path log;
};

// Starts `executable arguments...` with stdout and stderr into `log`; returns its pid.
pid_t Spawn(const fs::path& executable, const std::vector<std::string>& arguments,
            const fs::path& log) {
  std::vector<std::string> argv_strings;
  argv_strings.push_back(executable.string());
  argv_strings.insert(argv_strings.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& argument : argv_strings) argv.push_back(argument.data());
  argv.push_back(nullptr);
  const int log_fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (log_fd < 0) {
    throw std::runtime_error("cannot create " + log.string() + ": " + std::strerror(errno));
  }
  const int null_fd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  std::cout.flush();
  std::cerr.flush();
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    // The child: only async-signal-safe calls until exec.
    // Its own process group: a terminal's Ctrl-C reaches the parent only, which forwards it once
    // (app/signals.h); a second copy would end the child at once. If the parent dies, SIGTERM.
    ::setpgid(0, 0);
    ::prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (::getppid() != parent) ::_exit(kExitSignalBase + SIGTERM);
    if (null_fd >= 0) ::dup2(null_fd, STDIN_FILENO);
    ::dup2(log_fd, STDOUT_FILENO);
    ::dup2(log_fd, STDERR_FILENO);
    ::execv(argv[0], argv.data());
    static const char kMessage[] = "conchrc batch: exec failed\n";
    [[maybe_unused]] const ssize_t ignored = ::write(STDERR_FILENO, kMessage, sizeof kMessage - 1);
    ::_exit(127);
  }
  const int fork_errno = errno;
  ::close(log_fd);
  if (null_fd >= 0) ::close(null_fd);
  if (pid < 0) throw std::runtime_error(std::string("fork failed: ") + std::strerror(fork_errno));
  return pid;
}

report::Summary RunChildren(const BatchOptions& options, const BatchSetup& setup,
                            const std::vector<std::uint64_t>& seeds, const fs::path& folder) {
  fs::path executable = setup.executable;
  if (executable.empty()) executable = fs::read_symlink("/proc/self/exe");
  const int jobs = std::min<int>(options.jobs, static_cast<int>(seeds.size()));
  std::map<pid_t, Child> running;
  std::vector<std::string> failures;
  bool only_bad_input = true;
  std::size_t next = 0;
  std::size_t finished = 0;
  bool forwarded = false;
  std::vector<std::uint64_t> ran;  // seeds whose folders were written
  while (next < seeds.size() || !running.empty()) {
    while (next < seeds.size() && static_cast<int>(running.size()) < jobs) {
      const std::uint64_t seed = seeds[next++];
      const std::string name = "seed-" + std::to_string(seed);
      const fs::path log = folder / (name + ".log");
      const pid_t pid =
          Spawn(executable, ChildArguments(setup.arguments, seed, folder / name), log);
      running.emplace(pid, Child{seed, log});
      RegisterChild(pid);
    }
    // A stop request (app/signals.h) starts no further seed and is forwarded to every child
    // once; the children end their runs as interrupted and are reaped below.
    if (StopRequested() && !forwarded) {
      forwarded = true;
      next = seeds.size();
      for (const auto& [running_pid, ignored] : running) ::kill(running_pid, StopSignal());
      if (running.empty()) break;
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error(std::string("waitpid failed: ") + std::strerror(errno));
    }
    if (pid == 0) {
      // polled, so that a stop request is seen while the children run
      const timespec pause = {0, 20'000'000};
      ::nanosleep(&pause, nullptr);
      continue;
    }
    const auto child = running.find(pid);
    if (child == running.end()) continue;  // not one of ours
    UnregisterChild(pid);
    ++finished;
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    // a stalled run and a run stopped by the forwarded signal still wrote their folders
    const bool folder_written =
        code == kExitStalled ||
        (forwarded && code == kExitSignalBase + StopSignal() &&
         fs::exists(folder / ("seed-" + std::to_string(child->second.seed)) / "summary.json"));
    if (folder_written) {
      ran.push_back(child->second.seed);
    } else if (code != 0) {
      if (code != 2) only_bad_input = false;
      failures.push_back("seed " + std::to_string(child->second.seed) + " exited with " +
                         std::to_string(code) + " (" + child->second.log.string() +
                         "): " + LastLine(child->second.log));
    }
    if (code == 0) ran.push_back(child->second.seed);
    if (setup.log != nullptr) {
      *setup.log << "batch: seed " << child->second.seed
                 << (code == 0              ? " done"
                     : code == kExitStalled ? " stalled"
                     : folder_written       ? " interrupted"
                                            : " FAILED")
                 << " (" << finished << "/" << seeds.size() << ")" << std::endl;
    }
    running.erase(child);
  }
  if (!failures.empty()) {
    std::string message = std::to_string(failures.size()) + " of " + std::to_string(seeds.size()) +
                          " seeds failed, nothing merged:";
    for (const std::string& failure : failures) message += "\n  " + failure;
    if (only_bad_input) throw BatchOptionError(message);
    throw std::runtime_error(message);
  }
  // stopped: the seeds that ran, in seed order (the others never started or did not finish)
  std::vector<std::uint64_t> merged = seeds;
  if (forwarded) {
    merged.clear();
    for (std::uint64_t seed : seeds) {
      if (std::find(ran.begin(), ran.end(), seed) != ran.end()) merged.push_back(seed);
    }
    if (merged.empty()) {
      throw ExitStatus(kExitSignalBase + StopSignal(),
                       "interrupted by signal " + std::to_string(StopSignal()) +
                           " before any seed finished; nothing merged in " + folder.string());
    }
  }
  std::vector<fs::path> sources;
  for (std::uint64_t seed : merged) sources.push_back(folder / ("seed-" + std::to_string(seed)));
  report::Summary summary = MergeRunFolders(sources, folder, BatchJson(options, merged));
  // MergeRunFolders takes the configuration from the children's manifests; the parent knows it
  // too and must agree (same executable, same arguments).
  return summary;
}

}  // namespace

void AddBatchOptions(CLI::App* command, BatchOptions* options) {
  command->add_option("--seed", options->seed, "first seed of the batch")
      ->check(UnsignedInteger())
      ->capture_default_str();
  command->add_option("--runs", options->runs, "number of seeds: --seed, --seed + 1, ...")
      ->capture_default_str();
  command->add_option("--jobs", options->jobs, "seeds run at once in child processes")
      ->capture_default_str();
  command->add_option("--shard", options->shard,
                      "I/K: run only the I-th of K contiguous blocks of the seeds (1 <= I <= K)");
  command->add_option("--out", options->out, "run folder (default runs/<UTC timestamp>)");
  command->add_flag("--force", options->force,
                    "replace the run outputs in a non-empty --out folder");
}

Shard ParseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard shard;
  if (slash == std::string::npos ||
      !ParseInt(std::string_view(text).substr(0, slash), &shard.index) ||
      !ParseInt(std::string_view(text).substr(slash + 1), &shard.count)) {
    throw BatchOptionError("--shard " + text + ": expected I/K with integers I and K, e.g. 2/4");
  }
  if (shard.count < 1 || shard.index < 1 || shard.index > shard.count) {
    throw BatchOptionError("--shard " + text + ": expected 1 <= I <= K (shards count from 1)");
  }
  return shard;
}

std::vector<std::uint64_t> BatchSeeds(const BatchOptions& options) {
  if (options.runs < 1) {
    throw BatchOptionError("--runs " + std::to_string(options.runs) + ": expected at least 1");
  }
  if (options.jobs < 1) {
    throw BatchOptionError("--jobs " + std::to_string(options.jobs) + ": expected at least 1");
  }
  // the seeds are listed in memory and in summary.json: a billion runs ended in bad_alloc
  if (options.runs > kMaxRuns) {
    throw BatchOptionError("--runs " + std::to_string(options.runs) + ": expected at most " +
                           std::to_string(kMaxRuns));
  }
  if (options.jobs > kMaxJobs) {
    throw BatchOptionError("--jobs " + std::to_string(options.jobs) + ": expected at most " +
                           std::to_string(kMaxJobs));
  }
  if (options.seed >
      std::numeric_limits<std::uint64_t>::max() - static_cast<std::uint64_t>(options.runs - 1)) {
    throw BatchOptionError("--seed " + std::to_string(options.seed) + " with --runs " +
                           std::to_string(options.runs) + ": seeds past 2^64 - 1");
  }
  std::uint64_t begin = 0;
  std::uint64_t size = static_cast<std::uint64_t>(options.runs);
  if (!options.shard.empty()) {
    const Shard shard = ParseShard(options.shard);
    const std::uint64_t k = static_cast<std::uint64_t>(shard.count);
    const std::uint64_t i = static_cast<std::uint64_t>(shard.index - 1);
    const std::uint64_t base = size / k;
    const std::uint64_t extra = size % k;
    begin = i * base + std::min(i, extra);
    size = base + (i < extra ? 1 : 0);
    if (size == 0) {
      throw BatchOptionError("--shard " + options.shard + " of --runs " +
                             std::to_string(options.runs) +
                             " selects no seed: use at most as many shards as runs");
    }
  }
  std::vector<std::uint64_t> seeds;
  for (std::uint64_t s = 0; s < size; ++s) seeds.push_back(options.seed + begin + s);
  return seeds;
}

std::vector<std::string> ChildArguments(const std::vector<std::string>& arguments,
                                        std::uint64_t seed, const fs::path& out) {
  static const std::set<std::string> kWithValue = {"--seed", "--runs", "--jobs", "--shard",
                                                   "--out"};
  std::vector<std::string> child;
  for (std::size_t i = 0; i < arguments.size(); ++i) {
    const std::string& argument = arguments[i];
    if (argument == "--force") continue;
    if (kWithValue.count(argument) != 0) {
      ++i;  // and its value
      continue;
    }
    const auto equals = argument.find('=');
    if (equals != std::string::npos && kWithValue.count(argument.substr(0, equals)) != 0) continue;
    child.push_back(argument);
  }
  child.insert(child.end(), {"--runs", "1", "--seed", std::to_string(seed), "--out", out.string()});
  return child;
}

BatchResult RunBatch(const BatchOptions& options, const BatchSetup& setup,
                     const RunOneSeed& run_one_seed) {
  const std::vector<std::uint64_t> seeds = BatchSeeds(options);
  if (setup.modes.empty()) throw BatchOptionError("--mode: no mode to run");
  BatchResult result;
  const bool folder_existed = !options.out.empty() && fs::exists(options.out);
  result.folder = report::PrepareRunFolder(options.out, options.force);
  if (options.jobs > 1 && seeds.size() > 1) {
    result.summary = RunChildren(options, setup, seeds, result.folder);
  } else {
    std::vector<report::RunRecord> records;
    const std::size_t total = seeds.size() * setup.modes.size();
    for (std::uint64_t seed : seeds) {
      for (const report::PlanningMode mode : setup.modes) {
        // a stop request (app/signals.h) ends the batch after the run it interrupted
        if (StopRequested() && !records.empty()) break;
        const std::string events_file =
            report::EventsFileName(mode, seed, seeds.size() > 1, setup.modes.size() > 1);
        report::RunRecorder recorder(result.folder, events_file, seed, mode);
        try {
          run_one_seed(seed, mode, recorder);
        } catch (const std::invalid_argument&) {
          // Bad input found before the run's first event (a camera, a model file): nothing of
          // it is left, and a run folder this batch created and left empty goes too.
          if (recorder.events().empty()) {
            std::error_code ignored;
            fs::remove(result.folder / (events_file + ".partial"), ignored);
            if (records.empty() && !folder_existed && fs::is_empty(result.folder, ignored)) {
              fs::remove(result.folder, ignored);
            }
          }
          throw;
        }
        records.push_back(recorder.Finish());
        if (setup.log != nullptr) {
          const report::RunRecord& run = records.back();
          *setup.log << "run: seed " << seed << " " << report::ToString(mode) << " " << run.status
                     << ", makespan " << run.makespan << " s (" << records.size() << "/" << total
                     << ")" << std::endl;
        }
      }
    }
    result.summary = report::ComputeSummary(std::move(records));
    report::WriteFolderReports(
        result.folder, result.summary,
        report::MakeManifest(setup.config, result.summary.runs, BatchJson(options, seeds)));
  }
  if (setup.log != nullptr) {
    *setup.log << report::FormatTableOne(result.summary) << "run folder: " << result.folder.string()
               << std::endl;
  }
  return result;
}

}  // namespace conchrc::app
