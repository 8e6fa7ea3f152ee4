// Running a program (most often the `conchrc` executable) as a child process from a test: its
// standard output and error into a log file, its exit code or the signal that ended it. Forked and
// executed directly, with no shell between, so arguments need no quoting and a signal sent to the
// child's pid reaches the program itself.
#ifndef CONCHRC_TESTS_CHILD_PROCESS_H_
#define CONCHRC_TESTS_CHILD_PROCESS_H_

#include <fcntl.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>
#include <vector>

#include "temp_folder.h"

namespace conchrc::testing {

struct ChildOptions {
  // Bytes; a positive limit (RLIMIT_FSIZE, with SIGXFSZ ignored) makes the child's writes fail
  // past it, as on a full disk.
  rlim_t file_size_limit = 0;
};

struct ChildOutcome {
  int code = -1;       // the exit code, or 128 + the signal that ended the child
  std::string output;  // standard output and error
};

// Starts `argv` (argv[0] a path) with its standard output and error into `log`; returns its pid.
inline pid_t StartChild(const std::vector<std::string>& argv, const std::filesystem::path& log,
                        const ChildOptions& options = {}) {
  std::vector<std::string> strings = argv;
  std::vector<char*> pointers;
  for (std::string& s : strings) pointers.push_back(s.data());
  pointers.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    if (options.file_size_limit > 0) {
      ::signal(SIGXFSZ, SIG_IGN);
      const rlimit limit = {options.file_size_limit, options.file_size_limit};
      ::setrlimit(RLIMIT_FSIZE, &limit);
    }
    ::execv(pointers[0], pointers.data());
    ::_exit(127);
  }
  return pid;
}

// Waits for `pid`; its exit code, or 128 + the signal that killed it (-1 if it cannot be waited).
inline int WaitChild(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

// Runs `argv` to its end; the log is kept (tests read it again, or name it in a failure).
inline ChildOutcome RunChild(const std::vector<std::string>& argv, const std::filesystem::path& log,
                             const ChildOptions& options = {}) {
  ChildOutcome outcome;
  outcome.code = WaitChild(StartChild(argv, log, options));
  outcome.output = ReadFile(log);
  return outcome;
}

#ifdef CONCHRC_EXECUTABLE
// Runs `conchrc arguments...` (the build's executable) to its end.
inline ChildOutcome RunConchrc(const std::vector<std::string>& arguments,
                               const std::filesystem::path& log, const ChildOptions& options = {}) {
  std::vector<std::string> argv = {CONCHRC_EXECUTABLE};
  argv.insert(argv.end(), arguments.begin(), arguments.end());
  return RunChild(argv, log, options);
}
#endif

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_CHILD_PROCESS_H_
