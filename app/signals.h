// Stopping a run cleanly on SIGINT / SIGTERM, and the exit codes of `conchrc`.
//
// The first SIGINT or SIGTERM only records a stop request: the scenario loop checks
// StopRequested() once per physics step and ends the run with status "interrupted" (its events
// flushed, its summary and timeline written), a batch starts no further seed and forwards the
// signal to its child processes, and `conchrc run` exits with 128 + the signal's number (130 for
// SIGINT, 143 for SIGTERM). A second signal forwards itself to the registered children and ends
// the process at once (_exit(128 + signal)), leaving the run's `.partial` files as they are.
//
// The same stop path serves anything else that must stop a run (RequestStop()), e.g. a bridge
// stopping the robots.
//
// The state is process-wide because a signal handler can reach nothing else; it is lock-free
// (std::atomic) and the handler uses only async-signal-safe calls (kill, _exit).
#ifndef CONCHRC_APP_SIGNALS_H_
#define CONCHRC_APP_SIGNALS_H_

#include <sys/types.h>

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>

#include "app/report/run_summary.h"

namespace conchrc::app {

// Exit codes of `conchrc` (README "Exit codes", `conchrc run --help`).
inline constexpr int kExitCompleted = 0;
inline constexpr int kExitInternal = 1;
inline constexpr int kExitBadInput = 2;
// every run ended, and at least one did not complete: it stalled (status "stalled": no
// cooperation path left, no progress, or out of simulated time) or its graph was solved with an
// object not in its box (status "unsorted")
inline constexpr int kExitStalled = 3;
// 128 + N: stopped by signal N (130 SIGINT, 143 SIGTERM), the run folder written as interrupted
inline constexpr int kExitSignalBase = 128;

// Thrown by a command that finished its work but must end with a non-zero exit code (a stalled
// or interrupted run); main() prints what() when it is not empty and returns code().
class ExitStatus : public std::runtime_error {
 public:
  ExitStatus(int code, const std::string& message) : std::runtime_error(message), code_(code) {}
  int code() const { return code_; }

 private:
  int code_;
};

// Installs the SIGINT and SIGTERM handlers described above (SA_RESTART, so interrupted reads and
// writes resume). Safe to call more than once.
void InstallStopHandlers();

// Requests a stop as a first signal does; `signal` is reported by StopSignal() (the exit code is
// 128 + signal). A later request does not change the recorded signal.
void RequestStop(int signal);

// True once a stop was requested (by a signal or RequestStop()).
bool StopRequested();

// The signal of the first stop request, 0 when none.
int StopSignal();

// Forgets a stop request (tests that stop several runs in one process).
void ClearStopRequest();

// The child processes a second signal is forwarded to before the process exits (at most 1024 at
// once; more are still stopped by the batch loop, only not on the second signal).
void RegisterChild(pid_t pid);
void UnregisterChild(pid_t pid);

// Sends `signal` to every registered child (kill(2); async-signal-safe).
void SignalChildren(int signal);

// The end of `conchrc run` after its run folder is written: throws ExitStatus with
// 128 + StopSignal() when a stop was requested or a run's status is "interrupted", else with
// kExitStalled when any run's status is not "completed"; returns when every run completed.
void ThrowUnlessEveryRunCompleted(const report::Summary& summary);

// Runs `body` (the parse of `app` and the command's work) and returns the process's exit code:
// 0 when it returns (and for --help, --version); kExitBadInput for a CLI11 parse error or a
// std::invalid_argument (the project's bad-input errors); ExitStatus's code; kExitInternal for
// any other exception. Messages go to stderr prefixed with "<program>: ".
int RunToExitCode(CLI::App& app, const std::string& program, const std::function<void()>& body);

}  // namespace conchrc::app

#endif  // CONCHRC_APP_SIGNALS_H_
