#include "app/signals.h"

#include <signal.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <exception>
#include <iostream>

namespace conchrc::app {
namespace {

// Lock-free so the handler may touch them (std::atomic<int> is always lock-free on Linux).
std::atomic<int> stop_signal{0};
std::atomic<int> signals_seen{0};
constexpr std::size_t kMaxChildren = 1024;
std::array<std::atomic<pid_t>, kMaxChildren> children{};

static_assert(std::atomic<int>::is_always_lock_free);
static_assert(std::atomic<pid_t>::is_always_lock_free);

extern "C" void HandleStopSignal(int signal) {
  if (signals_seen.fetch_add(1) == 0) {
    int none = 0;
    stop_signal.compare_exchange_strong(none, signal);
    return;
  }
  // the second signal: the children go down with us, at once
  SignalChildren(signal);
  ::_exit(kExitSignalBase + signal);
}

}  // namespace

void InstallStopHandlers() {
  struct sigaction action = {};
  action.sa_handler = HandleStopSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &action, nullptr);
  ::sigaction(SIGTERM, &action, nullptr);
}

void RequestStop(int signal) {
  signals_seen.fetch_add(1);
  int none = 0;
  stop_signal.compare_exchange_strong(none, signal);
}

bool StopRequested() { return stop_signal.load() != 0; }

int StopSignal() { return stop_signal.load(); }

void ClearStopRequest() {
  stop_signal.store(0);
  signals_seen.store(0);
}

void RegisterChild(pid_t pid) {
  for (std::atomic<pid_t>& slot : children) {
    pid_t empty = 0;
    if (slot.compare_exchange_strong(empty, pid)) return;
  }
}

void UnregisterChild(pid_t pid) {
  for (std::atomic<pid_t>& slot : children) {
    pid_t expected = pid;
    if (slot.compare_exchange_strong(expected, 0)) return;
  }
}

void SignalChildren(int signal) {
  for (const std::atomic<pid_t>& slot : children) {
    const pid_t pid = slot.load();
    if (pid > 0) ::kill(pid, signal);
  }
}

void ThrowUnlessEveryRunCompleted(const report::Summary& summary) {
  int stalled = 0;
  bool interrupted = StopRequested();
  for (const report::RunRecord& run : summary.runs) {
    if (run.status == "interrupted") interrupted = true;
    if (run.status != "completed") ++stalled;
  }
  if (interrupted) {
    const int signal = StopSignal() != 0 ? StopSignal() : SIGINT;
    throw ExitStatus(kExitSignalBase + signal, "interrupted by signal " + std::to_string(signal) +
                                                   " (" + std::to_string(summary.runs.size()) +
                                                   " run(s) recorded)");
  }
  if (stalled > 0) {
    throw ExitStatus(kExitStalled, std::to_string(stalled) + " of " +
                                       std::to_string(summary.runs.size()) +
                                       " run(s) did not complete (status stalled or unsorted)");
  }
}

int RunToExitCode(CLI::App& app, const std::string& program, const std::function<void()>& body) {
  try {
    body();
  } catch (const CLI::ParseError& error) {
    // CLI11 returns 0 for --help and --version; every real parse error is bad input.
    return app.exit(error) == 0 ? kExitCompleted : kExitBadInput;
  } catch (const ExitStatus& status) {
    // The command did its work but must not exit 0 (a stalled or interrupted run: 3, 128 + N).
    if (*status.what() != '\0') std::cerr << program << ": " << status.what() << '\n';
    return status.code();
  } catch (const std::invalid_argument& error) {
    // Project convention: every bad-input error derives from std::invalid_argument and its
    // message already names the file, line or key and what was expected.
    std::cerr << program << ": " << error.what() << '\n';
    return kExitBadInput;
  } catch (const std::exception& error) {
    std::cerr << program << ": internal error: " << error.what() << '\n';
    return kExitInternal;
  }
  return kExitCompleted;
}

}  // namespace conchrc::app
