// Stopping runs with real signals and the exit codes of `conchrc run` (app/signals.h): child
// processes (app_signal_child, a synthetic stoppable batch, and the real `conchrc`) get real
// SIGINT / SIGTERM, and the tests check their exit codes, their run folders and that no child
// outlives them.
#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <fstream>
#include <functional>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "app/report/run_summary.h"
#include "app/signals.h"
#include "gtest/gtest.h"
#include "temp_folder.h"
#include "tests/child_process.h"

namespace conchrc::app {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using testing::ChildOutcome;
using testing::ReadFile;
using testing::RunConchrc;
using testing::StartChild;
using testing::TempFolder;
using testing::WaitChild;

// Polls (every 10 ms) until `ready` holds or `pid` has exited; false when it exited first.
// Bounded by the child's life, not by a clock: the child ends on its own when it misbehaves.
bool WaitUntil(pid_t pid, const std::function<bool()>& ready) {
  while (!ready()) {
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    const timespec pause = {0, 10'000'000};
    ::nanosleep(&pause, nullptr);
  }
  return true;
}

// True once no process `pid` exists (polled: a child of a dead parent is reaped by init).
bool Gone(pid_t pid) {
  for (int i = 0; i < 3000; ++i) {
    if (::kill(pid, 0) != 0 && errno == ESRCH) return true;
    const timespec pause = {0, 10'000'000};
    ::nanosleep(&pause, nullptr);
  }
  return false;
}

// True once `pid` catches `signal` (its handler is installed: /proc/<pid>/status, SigCgt).
bool Catches(pid_t pid, int signal) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("SigCgt:", 0) == 0) {
      const unsigned long long mask = std::stoull(line.substr(7), nullptr, 16);
      return (mask >> (signal - 1)) & 1ULL;
    }
  }
  return false;
}

pid_t ReadPid(const fs::path& file) {
  std::ifstream in(file);
  pid_t pid = 0;
  in >> pid;
  return pid;
}

std::vector<std::string> Statuses(const fs::path& summary) {
  std::vector<std::string> statuses;
  for (const report::RunRecord& run : report::ReadSummaryRecords(summary)) {
    statuses.push_back(run.status);
  }
  return statuses;
}

std::vector<fs::path> PartialFiles(const fs::path& folder) {
  std::vector<fs::path> partial;
  for (const auto& entry : fs::recursive_directory_iterator(folder)) {
    if (entry.path().extension() == ".partial") partial.push_back(entry.path());
  }
  return partial;
}

// The last line of an events.jsonl.
json LastEvent(const fs::path& events) {
  std::ifstream in(events);
  std::string line, last;
  while (std::getline(in, line)) {
    if (!line.empty()) last = line;
  }
  return json::parse(last);
}

TEST(StopSignals, FirstSignalRequestsAStopTheSecondExitsAtOnce) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    InstallStopHandlers();
    ::raise(SIGTERM);
    if (!StopRequested() || StopSignal() != SIGTERM) ::_exit(10);
    ::raise(SIGINT);  // the second: _exit(128 + SIGINT) inside the handler
    ::_exit(11);
  }
  EXPECT_EQ(WaitChild(pid), 128 + SIGINT);
}

TEST(StopSignals, RequestStopIsTheFirstSignalsPath) {
  ClearStopRequest();
  EXPECT_FALSE(StopRequested());
  RequestStop(SIGTERM);
  RequestStop(SIGINT);  // a later request keeps the first signal
  EXPECT_TRUE(StopRequested());
  EXPECT_EQ(StopSignal(), SIGTERM);
  ClearStopRequest();
  EXPECT_FALSE(StopRequested());
  EXPECT_EQ(StopSignal(), 0);
}

report::Summary SummaryOf(const std::vector<std::string>& statuses) {
  std::vector<report::RunRecord> runs;
  for (std::size_t i = 0; i < statuses.size(); ++i) {
    report::RunRecord run;
    run.seed = i + 1;
    run.mode = report::PlanningMode::kConcurrent;
    run.status = statuses[i];
    runs.push_back(run);
  }
  report::Summary summary;
  summary.runs = runs;
  return summary;
}

int ExitCodeOf(const report::Summary& summary) {
  try {
    ThrowUnlessEveryRunCompleted(summary);
  } catch (const ExitStatus& status) {
    return status.code();
  }
  return 0;
}

TEST(StopSignals, ExitCodeFollowsTheRunStatuses) {
  ClearStopRequest();
  EXPECT_EQ(ExitCodeOf(SummaryOf({"completed", "completed"})), kExitCompleted);
  EXPECT_EQ(ExitCodeOf(SummaryOf({"completed", "stalled"})), kExitStalled);
  EXPECT_EQ(ExitCodeOf(SummaryOf({"stalled", "interrupted"})), 128 + SIGINT);
  RequestStop(SIGTERM);  // a stop between runs: nothing interrupted, still 143
  EXPECT_EQ(ExitCodeOf(SummaryOf({"completed"})), 128 + SIGTERM);
  ClearStopRequest();
}

TEST(BatchSignals, SigtermStopsAndReapsEveryChildAndMergesTheirFolders) {
  TempFolder temp;
  const fs::path out = temp / "batch";
  const pid_t parent = StartChild(
      {CONCHRC_SIGNAL_CHILD, "--runs", "2", "--jobs", "2", "--seed", "5", "--out", out.string()},
      temp / "parent.log");
  // both children are running their seed
  ASSERT_TRUE(WaitUntil(parent, [&] {
    return ReadPid(out / "seed-5" / "pid") > 0 && ReadPid(out / "seed-6" / "pid") > 0;
  })) << ReadFile(temp / "parent.log");
  const pid_t first = ReadPid(out / "seed-5" / "pid");
  const pid_t second = ReadPid(out / "seed-6" / "pid");
  ASSERT_GT(first, 0);
  ASSERT_GT(second, 0);
  ::kill(parent, SIGTERM);
  EXPECT_EQ(WaitChild(parent), 128 + SIGTERM) << ReadFile(temp / "parent.log");
  // the parent reaped them before it exited
  EXPECT_TRUE(::kill(first, 0) != 0 && errno == ESRCH);
  EXPECT_TRUE(::kill(second, 0) != 0 && errno == ESRCH);
  EXPECT_EQ(Statuses(out / "summary.json"),
            (std::vector<std::string>{"interrupted", "interrupted"}));
  EXPECT_TRUE(fs::exists(out / "timeline.svg"));
  EXPECT_TRUE(fs::exists(out / "manifest.json"));
  EXPECT_TRUE(PartialFiles(out).empty());
  EXPECT_EQ(LastEvent(out / "seed-5" / "events.jsonl").at("status"), "interrupted");
}

TEST(BatchSignals, ASecondSignalEndsParentAndChildrenAtOnce) {
  TempFolder temp;
  const fs::path out = temp / "batch";
  const pid_t parent =
      StartChild({CONCHRC_SIGNAL_CHILD, "--runs", "2", "--jobs", "2", "--out", out.string()},
                 temp / "parent.log");
  ASSERT_TRUE(WaitUntil(parent, [&] {
    return ReadPid(out / "seed-1" / "pid") > 0 && ReadPid(out / "seed-2" / "pid") > 0;
  })) << ReadFile(temp / "parent.log");
  const pid_t first = ReadPid(out / "seed-1" / "pid");
  const pid_t second = ReadPid(out / "seed-2" / "pid");
  ::kill(parent, SIGINT);
  ::kill(parent, SIGINT);
  EXPECT_EQ(WaitChild(parent), 128 + SIGINT);
  EXPECT_TRUE(Gone(first));
  EXPECT_TRUE(Gone(second));
}

TEST(BatchSignals, InProcessBatchStopsAfterTheInterruptedRun) {
  TempFolder temp;
  const fs::path out = temp / "batch";
  const pid_t pid =
      StartChild({CONCHRC_SIGNAL_CHILD, "--runs", "3", "--out", out.string()}, temp / "run.log");
  ASSERT_TRUE(WaitUntil(pid, [&] { return ReadPid(out / "pid") > 0; }))
      << ReadFile(temp / "run.log");
  ::kill(pid, SIGINT);
  EXPECT_EQ(WaitChild(pid), 128 + SIGINT) << ReadFile(temp / "run.log");
  // the first seed interrupted, the other two never started
  EXPECT_EQ(Statuses(out / "summary.json"), (std::vector<std::string>{"interrupted"}));
  EXPECT_TRUE(PartialFiles(out).empty());
}

TEST(BatchSignals, CompletedRunsExitZero) {
  TempFolder temp;
  const fs::path out = temp / "batch";
  const pid_t pid = StartChild(
      {CONCHRC_SIGNAL_CHILD, "--runs", "2", "--jobs", "2", "--steps", "5", "--out", out.string()},
      temp / "run.log");
  EXPECT_EQ(WaitChild(pid), 0) << ReadFile(temp / "run.log");
  EXPECT_EQ(Statuses(out / "summary.json"), (std::vector<std::string>{"completed", "completed"}));
}

// A stalled child is not a failed one: its folder is merged and the batch exits 3.
TEST(BatchSignals, StalledChildrenAreMergedAndTheBatchExitsThree) {
  TempFolder temp;
  const fs::path out = temp / "batch";
  const pid_t pid = StartChild({CONCHRC_SIGNAL_CHILD, "--runs", "2", "--jobs", "2", "--steps", "5",
                                "--finish-as", "stalled", "--out", out.string()},
                               temp / "run.log");
  EXPECT_EQ(WaitChild(pid), kExitStalled) << ReadFile(temp / "run.log");
  EXPECT_EQ(Statuses(out / "summary.json"), (std::vector<std::string>{"stalled", "stalled"}));
}

// Duplicate keys in a scenario file (the first won silently).
// A merge that fails on a bad source leaves no --out folder of its own making behind, and an
// --out that was there before is kept.
TEST(ConchrcMerge, ABadSourceLeavesNoOutFolderBehind) {
  TempFolder temp;
  fs::create_directories(temp / "source");
  std::ofstream(temp / "source" / "manifest.json") << "{\"format\": 1e400}\n";
  const ChildOutcome outcome = RunConchrc(
      {"merge", (temp / "source").string(), "--out", (temp / "merged").string()}, temp / "log");
  EXPECT_EQ(outcome.code, kExitBadInput) << outcome.output;
  EXPECT_NE(outcome.output.find("manifest.json"), std::string::npos) << outcome.output;
  EXPECT_FALSE(fs::exists(temp / "merged"));
  fs::create_directories(temp / "kept");
  EXPECT_EQ(RunConchrc({"merge", (temp / "source").string(), "--out", (temp / "kept").string()},
                       temp / "log2")
                .code,
            kExitBadInput);
  EXPECT_TRUE(fs::is_directory(temp / "kept"));
}

TEST(ConchrcRun, DuplicateScenarioKeysAreAnError) {
  TempFolder temp;
  std::ofstream(temp / "dup.yaml") << "max_time: 5\nmax_time: 6\n";
  const ChildOutcome outcome = RunConchrc(
      {"run", "--scenario", (temp / "dup.yaml").string(), "--out", (temp / "run").string()},
      temp / "log");
  EXPECT_EQ(outcome.code, kExitBadInput) << outcome.output;
  EXPECT_NE(outcome.output.find("dup.yaml:2: max_time: duplicate key (first at line 1)"),
            std::string::npos)
      << outcome.output;
}

// The real scenario: SIGINT once its run has started.
TEST(ConchrcRun, SigintEndsTheRunAtTheNextStepWithItsFolderWritten) {
  TempFolder temp;
  const fs::path out = temp / "run";
  const pid_t pid =
      StartChild({CONCHRC_EXECUTABLE, "run", "--out", out.string()}, temp / "run.log");
  ASSERT_TRUE(WaitUntil(pid, [&] {
    return fs::exists(out / "events.jsonl.partial") &&
           fs::file_size(out / "events.jsonl.partial") > 0;
  })) << ReadFile(temp / "run.log");
  ::kill(pid, SIGINT);
  EXPECT_EQ(WaitChild(pid), 128 + SIGINT) << ReadFile(temp / "run.log");
  EXPECT_EQ(Statuses(out / "summary.json"), (std::vector<std::string>{"interrupted"}));
  const json last = LastEvent(out / "events.jsonl");
  EXPECT_EQ(last.at("type"), "run_finished");
  EXPECT_EQ(last.at("status"), "interrupted");
  EXPECT_EQ(last.at("reason"), "stopped by signal 2");
  EXPECT_TRUE(fs::exists(out / "timeline.svg"));
  EXPECT_TRUE(PartialFiles(out).empty());
  EXPECT_NE(ReadFile(temp / "run.log").find("interrupted by signal 2"), std::string::npos);
}

TEST(ConchrcRun, AStalledRunHasItsOwnExitCode) {
  TempFolder temp;
  const fs::path out = temp / "run";
  // one simulated second is too short for any object: stalled at the time limit
  const pid_t pid = StartChild(
      {CONCHRC_EXECUTABLE, "run", "--set", "max_time=1", "--out", out.string()}, temp / "run.log");
  EXPECT_EQ(WaitChild(pid), kExitStalled) << ReadFile(temp / "run.log");
  EXPECT_EQ(Statuses(out / "summary.json"), (std::vector<std::string>{"stalled"}));
  EXPECT_NE(ReadFile(temp / "run.log").find("did not complete"), std::string::npos);
}

TEST(ConchrcRun, HelpListsTheExitCodes) {
  TempFolder temp;
  const pid_t pid = StartChild({CONCHRC_EXECUTABLE, "run", "--help"}, temp / "help.txt");
  EXPECT_EQ(WaitChild(pid), 0);
  const std::string help = ReadFile(temp / "help.txt");
  EXPECT_NE(help.find("3 every run ended but at least one stalled"), std::string::npos) << help;
  EXPECT_NE(help.find("130 / 143"), std::string::npos) << help;
}

TEST(ConchrcRun, AnUnknownInspectionCameraFailsBeforeTheFirstStep) {
  TempFolder temp;
  const fs::path out = temp / "run";
  const ChildOutcome outcome =
      RunConchrc({"run", "--set", "inspection.camera=nope", "--out", out.string()}, temp / "log");
  EXPECT_EQ(outcome.code, kExitBadInput) << outcome.output;
  EXPECT_NE(outcome.output.find("inspection.camera: no camera 'nope'"), std::string::npos)
      << outcome.output;
  EXPECT_FALSE(fs::exists(out));  // nothing partial, not even the folder
}

TEST(ConchrcRun, AMissingHarModelFailsBeforeTheFirstStep) {
  TempFolder temp;
  const fs::path out = temp / "run";
  const ChildOutcome outcome = RunConchrc(
      {"run", "--set", "har_models=" + (temp / "no-such-model").string(), "--out", out.string()},
      temp / "log");
  EXPECT_EQ(outcome.code, kExitBadInput) << outcome.output;
  EXPECT_NE(outcome.output.find("no-such-model"), std::string::npos) << outcome.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ConchrcRun, PhysicsOnlyDurationIsBoundedAndNotANumberIsRefused) {
  TempFolder temp;
  for (const char* duration : {"nan", "1e9"}) {
    const ChildOutcome outcome =
        RunConchrc({"run", "--physics-only", "--duration", duration}, temp / "log");
    EXPECT_EQ(outcome.code, kExitBadInput) << duration << ": " << outcome.output;
    EXPECT_NE(outcome.output.find("--duration"), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 300u) << outcome.output;  // no 300-digit bound
  }
}

TEST(ConchrcRun, PhysicsOnlyStopsOnSigterm) {
  TempFolder temp;
  const pid_t pid =
      StartChild({CONCHRC_EXECUTABLE, "run", "--physics-only", "--duration", "1e6"}, temp / "log");
  ASSERT_TRUE(WaitUntil(pid, [&] { return Catches(pid, SIGTERM); })) << ReadFile(temp / "log");
  ::kill(pid, SIGTERM);
  EXPECT_EQ(WaitChild(pid), 128 + SIGTERM);
  const std::string log = ReadFile(temp / "log");
  EXPECT_NE(log.find("interrupted by signal 15"), std::string::npos) << log;
}

TEST(ConchrcRender, SettleAndOutputAreCheckedBeforeAnyWork) {
  TempFolder temp;
  for (const char* settle : {"nan", "1e308"}) {
    const ChildOutcome outcome = RunConchrc({"render", "--camera", "inspection_camera", "--settle",
                                             settle, "--out", (temp / "a.png").string()},
                                            temp / "log");
    EXPECT_EQ(outcome.code, kExitBadInput) << settle << ": " << outcome.output;
    EXPECT_NE(outcome.output.find("--settle"), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 300u) << outcome.output;
  }
  // a device is never replaced (as root the rename would succeed), a file is no folder
  const ChildOutcome device =
      RunConchrc({"render", "--camera", "inspection_camera", "--out", "/dev/full"}, temp / "log");
  EXPECT_EQ(device.code, kExitBadInput) << device.output;
  EXPECT_NE(device.output.find("/dev/full"), std::string::npos) << device.output;
  struct stat status = {};
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
  std::ofstream(temp / "file") << "x";
  const ChildOutcome under_file = RunConchrc(
      {"render", "--camera", "inspection_camera", "--out", (temp / "file" / "a.png").string()},
      temp / "log");
  EXPECT_EQ(under_file.code, kExitBadInput) << under_file.output;
  EXPECT_NE(under_file.output.find((temp / "file" / "a.png").string()), std::string::npos)
      << under_file.output;
}

TEST(ConchrcPerception, AnObjectCountBeyondTheBoundIsRefusedBeforeAnyWork) {
  TempFolder temp;
  for (const char* command : {"eval-tags", "eval-visual"}) {
    const ChildOutcome outcome =
        RunConchrc({"perception", command, "--objects", "1000000"}, temp / "log");
    EXPECT_EQ(outcome.code, kExitBadInput) << command << ": " << outcome.output;
    EXPECT_NE(outcome.output.find("--objects"), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 300u) << outcome.output;
  }
}

TEST(ConchrcPerception, ABadSeverityIsRefusedNamingTheOption) {
  TempFolder temp;
  for (const char* value : {"0", "1.5", "nan", "faint"}) {
    const ChildOutcome outcome = RunConchrc(
        {"perception", "eval-visual", "--objects", "1", "--severity", value}, temp / "log");
    EXPECT_EQ(outcome.code, kExitBadInput) << value << ": " << outcome.output;
    EXPECT_NE(outcome.output.find("--severity"), std::string::npos) << outcome.output;
    EXPECT_LT(outcome.output.size(), 300u) << outcome.output;
  }
  const ChildOutcome both = RunConchrc(
      {"perception", "eval-visual", "--objects", "1", "--severity", "0.3", "--min-severity", "0.2"},
      temp / "log");
  EXPECT_EQ(both.code, kExitBadInput) << both.output;
}

// The classifier's own checks name its config fields; the options must be refused first, by name.
TEST(ConchrcPerception, BadClassifierSettingsAreRefusedNamingTheOption) {
  TempFolder temp;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--faint-fraction", "1"},     {"--faint-fraction", "1.0"},  {"--faint-fraction", "0"},
      {"--faint-fraction", "nan"},   {"--evidence-midpoint", "0"}, {"--evidence-midpoint", "-3"},
      {"--evidence-midpoint", "inf"}};
  for (const auto& [option, value] : cases) {
    const ChildOutcome outcome =
        RunConchrc({"perception", "eval-visual", "--objects", "1", option, value}, temp / "log");
    EXPECT_EQ(outcome.code, kExitBadInput) << option << " " << value << ": " << outcome.output;
    EXPECT_NE(outcome.output.find(option), std::string::npos) << outcome.output;
    EXPECT_EQ(outcome.output.find("VisualDefectConfig"), std::string::npos) << outcome.output;
  }
}

TEST(ConchrcModel, ExportOnAFullDiskLeavesNothingAndNamesTheFolder) {
  TempFolder temp;
  const fs::path out = temp / "export";
  // 64 KiB per file: cell.xml fits, the textures do not (as on a disk filling up)
  const ChildOutcome full =
      RunConchrc({"model", "--export", out.string()}, temp / "log", {.file_size_limit = 64 * 1024});
  EXPECT_EQ(full.code, kExitBadInput) << full.output;
  EXPECT_NE(full.output.find("cannot write"), std::string::npos) << full.output;
  EXPECT_FALSE(fs::exists(temp / "export.partial"));
  EXPECT_FALSE(fs::exists(out / "cell.xml"));
  const ChildOutcome device = RunConchrc({"model", "--export", "/dev/full"}, temp / "log");
  EXPECT_EQ(device.code, kExitBadInput) << device.output;
  // and a working export still works
  const ChildOutcome ok = RunConchrc({"model", "--export", out.string()}, temp / "log");
  EXPECT_EQ(ok.code, 0) << ok.output;
  EXPECT_TRUE(fs::exists(out / "cell.xml"));
  EXPECT_FALSE(fs::exists(temp / "export.partial"));
}

// Bad flags and paths: exit 2 with a short message naming the flag or path.
TEST(ConchrcCli, BadFlagsAndPathsAreExitTwoWithShortMessages) {
  TempFolder temp;
  std::ofstream(temp / "file") << "x";
  const std::vector<std::vector<std::string>> cases = {
      {"run", "--seed", "-1", "--physics-only"},
      {"run", "--runs", "1000000000", "--out", (temp / "runs").string()},
      {"run", "--cell", "/dev/zero", "--physics-only"},
      {"render", "--camera", "inspection_camera", "--width", "nan", "--out", "a.png"},
      {"render", "--camera", "inspection_camera", "--width", "0", "--out", "a.png"},
      {"graph", "dot", CONCHRC_MODELS_DIR "/graphs/inspection.yaml", "-o", "/dev/full"},
      {"graph", "dot", CONCHRC_MODELS_DIR "/graphs/inspection.yaml", "-o",
       (temp / "no" / "g.dot").string()},
      {"bench", "--quick", "--json", (temp / "file" / "b.json").string()},
  };
  for (const std::vector<std::string>& arguments : cases) {
    const ChildOutcome outcome = RunConchrc(arguments, temp / "log");
    std::string line;
    for (const std::string& a : arguments) line += a + " ";
    EXPECT_EQ(outcome.code, kExitBadInput) << line << ": " << outcome.output;
    EXPECT_LT(outcome.output.size(), 400u) << line << ": " << outcome.output;
    EXPECT_EQ(outcome.output.find("internal error"), std::string::npos) << outcome.output;
  }
  struct stat status = {};
  ASSERT_EQ(::stat("/dev/full", &status), 0);
  EXPECT_TRUE(S_ISCHR(status.st_mode));
  EXPECT_FALSE(fs::exists(temp / "runs"));
}

}  // namespace
}  // namespace conchrc::app
