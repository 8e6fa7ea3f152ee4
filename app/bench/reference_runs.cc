#include "app/bench/reference_runs.h"

#include <sstream>
#include <stdexcept>
#include <vector>

#include "app/bench/measurement.h"
#include "app/signals.h"

namespace conchrc::app::bench {

namespace fs = std::filesystem;

fs::path ExportForTestspeed(const twin::Cell& cell, const fs::path& folder) {
  cell.Export(folder.string());
  const fs::path model_file = folder / "testspeed.xml";
  WriteFile(model_file, WithTestKeyframe(ReadFile(folder / "cell.xml")));
  return model_file;
}

TestspeedResult RunTestspeed(const std::string& testspeed, const fs::path& model_file, long steps) {
  const ProcessResult run =
      RunProcess({testspeed, model_file.string(), std::to_string(steps), "1", "0", "0"});
  if (run.exit_code != 0) {
    throw std::runtime_error("mujoco-testspeed exited with " + std::to_string(run.exit_code) +
                             ":\n" + run.output);
  }
  return ParseTestspeedOutput(run.output);
}

ProcessResult RunDefaultRun(const fs::path& folder, double max_time, const std::string& what) {
  std::vector<std::string> argv = {SelfExecutable(), "run", "--out", folder.string()};
  std::string set;
  if (max_time > 0) {
    std::ostringstream value;
    value << "max_time=" << max_time;
    set = value.str();
    argv.insert(argv.end(), {"--set", set});
  }
  Progress(what + ": conchrc run" + (set.empty() ? "" : " --set " + set));
  ProcessOptions process;
  process.stderr_file = folder.string() + ".err";
  process.capture_output = false;
  const ProcessResult run = RunProcess(argv, process);
  if (run.exit_code != 0 && !(max_time > 0 && run.exit_code == kExitStalled)) {
    throw std::runtime_error("conchrc run failed (exit " + std::to_string(run.exit_code) +
                             (run.signal ? ", signal " + std::to_string(run.signal) : "") + "):\n" +
                             Tail(process.stderr_file));
  }
  return run;
}

}  // namespace conchrc::app::bench
