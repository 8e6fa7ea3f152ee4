// Many runs: `conchrc run --runs N --seed S --jobs J --shard I/K`.
//
// The batch's seeds are S, S+1, ..., S+N-1. `--shard I/K` (1 <= I <= K) keeps the I-th of K
// CONTIGUOUS blocks of that range: block sizes differ by at most one, the first N mod K blocks
// having the extra seed (N = 10, K = 3: seeds S..S+3, S+4..S+6, S+7..S+9). Every machine of a
// cluster runs the same command with its own I; `conchrc merge` then combines the folders.
//
// `--jobs J` > 1 runs the seeds in up to J child processes at once, each the same executable
// (/proc/self/exe) with this process's arguments minus the batch flags plus
// `--runs 1 --seed X --out <folder>/seed-X` (its output in <folder>/seed-X.log), and merges the
// children's folders into <folder> (app/merge_command.h). With J = 1 the seeds run one after the
// other in this process. Either way <folder> gets the same summary.json.
#ifndef CONCHRC_APP_BATCH_H_
#define CONCHRC_APP_BATCH_H_

#include <CLI/CLI.hpp>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "app/report/run_recorder.h"
#include "app/report/run_summary.h"

namespace conchrc::app {

// A bad batch flag; the message names the flag and what was expected.
class BatchOptionError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct BatchOptions {
  std::uint64_t seed = 1;  // first seed (--seed)
  int runs = 1;            // seeds in the whole batch (--runs), >= 1
  int jobs = 1;            // parallel child processes (--jobs), >= 1
  std::string shard;       // "I/K" or empty for the whole range (--shard)
  std::string out;         // run folder (--out); empty: runs/<UTC timestamp>
  bool force = false;      // replace the run outputs of a non-empty --out (--force)
};

// Registers --seed, --runs, --jobs, --shard, --out and --force on `command`.
void AddBatchOptions(CLI::App* command, BatchOptions* options);

struct Shard {
  int index = 1;  // 1-based
  int count = 1;
};

// Parses "I/K" with integers 1 <= I <= K. Throws BatchOptionError naming --shard otherwise.
Shard ParseShard(const std::string& text);

// The seeds of `options` after --shard (see the file comment). Throws BatchOptionError naming
// the flag for --runs < 1, --jobs < 1, a bad --shard, a shard with no seed (K > N), or seeds
// past the largest 64-bit value.
std::vector<std::uint64_t> BatchSeeds(const BatchOptions& options);

// `arguments` (argv[1...]) without --seed, --runs, --jobs, --shard, --out (as "--flag value" or
// "--flag=value") and --force, followed by `--runs 1 --seed <seed> --out <out>`.
std::vector<std::string> ChildArguments(const std::vector<std::string>& arguments,
                                        std::uint64_t seed, const std::filesystem::path& out);

struct BatchSetup {
  // Modes run for every seed, in this order.
  std::vector<report::PlanningMode> modes = {report::PlanningMode::kConcurrent};
  // The resolved configuration for manifest.json (without the batch flags).
  nlohmann::json config = nlohmann::json::object();
  // argv[1...] of this process, for child processes (needed only when jobs > 1).
  std::vector<std::string> arguments;
  // The executable of child processes; empty: /proc/self/exe.
  std::filesystem::path executable;
  // Progress lines and the final table go here (may be null for silence).
  std::ostream* log = &std::cout;
};

// Runs one seed in one mode, reporting events and module times to `recorder` (it must not call
// recorder.Finish()). Exceptions propagate out of RunBatch; that run's events then stay in a
// .partial file and no summary is written.
using RunOneSeed = std::function<void(std::uint64_t seed, report::PlanningMode mode,
                                      report::RunRecorder& recorder)>;

struct BatchResult {
  std::filesystem::path folder;
  report::Summary summary;
};

// Prepares the run folder (report::PrepareRunFolder with --out and --force), runs every seed of
// BatchSeeds(options) in every mode of setup.modes, writes summary.json, manifest.json and
// timeline.svg, and prints Table I to setup.log. When child processes fail, throws (after all
// have ended) naming each failed seed and its log: BatchOptionError when every failure was bad
// input (exit code 2), else std::runtime_error; nothing is merged then.
BatchResult RunBatch(const BatchOptions& options, const BatchSetup& setup,
                     const RunOneSeed& run_one_seed);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_BATCH_H_
