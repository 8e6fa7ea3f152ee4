// The options of `conchrc bench` every benchmark reads (app/bench_command.h lists the benchmarks).
#ifndef CONCHRC_APP_BENCH_BENCH_OPTIONS_H_
#define CONCHRC_APP_BENCH_BENCH_OPTIONS_H_

#include <algorithm>
#include <string>
#include <vector>

namespace conchrc::app::bench {

// The benchmarks --only may name, in the order they run.
inline const std::vector<std::string>& BenchmarkNames() {
  static const std::vector<std::string> names = {"physics", "render", "memory", "scenario",
                                                 "planning"};
  return names;
}

struct BenchOptions {
  bool quick = false;
  std::vector<std::string> only;  // subset of BenchmarkNames(); empty: all
  std::string json_file;          // also write the JSON lines here
  int repetitions = 0;            // physics and render repetitions; 0: 3 (1 with --quick)
};

// The physics and render comparisons' repetitions: --repetitions, else 3 (1 with --quick).
inline int Repetitions(const BenchOptions& options) {
  return options.repetitions > 0 ? options.repetitions : (options.quick ? 1 : 3);
}

// Whether --only selects benchmark `name` (no --only: every one).
inline bool Selected(const BenchOptions& options, const std::string& name) {
  return options.only.empty() ||
         std::find(options.only.begin(), options.only.end(), name) != options.only.end();
}

}  // namespace conchrc::app::bench

#endif  // CONCHRC_APP_BENCH_BENCH_OPTIONS_H_
