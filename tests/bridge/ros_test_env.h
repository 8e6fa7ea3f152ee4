// Real ROS for tests: a `rosmaster --core` of the test's own on a free loopback port, and child
// processes (serve-ros) that are always stopped, whatever the test does.
//
// Each child gets PR_SET_PDEATHSIG(SIGKILL), so a test killed outright takes its rosmaster and
// children with it; destructors send SIGTERM, wait up to a few seconds, then SIGKILL and reap.
// ROS_MASTER_URI, ROS_IP (127.0.0.1: nothing leaves loopback) and ROS_HOME (a temporary folder,
// for the master's and nodes' logs) are set in this process's environment, which children
// inherit.
#ifndef CONCHRC_TESTS_BRIDGE_ROS_TEST_ENV_H_
#define CONCHRC_TESTS_BRIDGE_ROS_TEST_ENV_H_

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace conchrc::testing {

// A TCP port on 127.0.0.1 free at the time of the call (the kernel's choice for port 0).
inline int FreeLoopbackPort() {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket: " + std::string(std::strerror(errno)));
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = 0;
  socklen_t length = sizeof address;
  if (::bind(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) != 0 ||
      ::getsockname(fd, reinterpret_cast<sockaddr*>(&address), &length) != 0) {
    ::close(fd);
    throw std::runtime_error("bind: " + std::string(std::strerror(errno)));
  }
  const int port = ntohs(address.sin_port);
  ::close(fd);
  return port;
}

// Whether something accepts TCP connections on 127.0.0.1:port.
inline bool PortAccepts(int port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return false;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  address.sin_port = htons(static_cast<uint16_t>(port));
  const bool connected = ::connect(fd, reinterpret_cast<sockaddr*>(&address), sizeof address) == 0;
  ::close(fd);
  return connected;
}

// A child process (argv[0] a path), stopped and reaped by Stop or the destructor.
class ChildProcess {
 public:
  ChildProcess() = default;
  explicit ChildProcess(const std::vector<std::string>& argv, const std::string& log_path = "") {
    Start(argv, log_path);
  }
  ~ChildProcess() { Stop(); }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  void Start(const std::vector<std::string>& argv, const std::string& log_path = "") {
    Stop();
    std::vector<char*> args;
    for (const std::string& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
    args.push_back(nullptr);
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error("fork: " + std::string(std::strerror(errno)));
    if (pid_ == 0) {
      // only async-signal-safe calls between fork and exec
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      ::setpgid(0, 0);  // its own process group: Stop reaches its children too
      if (!log_path.empty()) {
        const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd >= 0) {
          ::dup2(fd, 1);
          ::dup2(fd, 2);
          ::close(fd);
        }
      }
      ::execv(args[0], args.data());
      ::_exit(127);
    }
    ::setpgid(pid_, pid_);
  }

  bool running() {
    if (pid_ <= 0) return false;
    int status = 0;
    const pid_t done = ::waitpid(pid_, &status, WNOHANG);
    if (done == pid_) {
      exit_status_ = status;
      pid_ = -1;
      return false;
    }
    return true;
  }

  // SIGTERM to the child's process group, up to `grace` for it to end, then SIGKILL. Returns the
  // wait status (or the one already collected).
  int Stop(std::chrono::milliseconds grace = std::chrono::milliseconds(5000)) {
    if (pid_ <= 0) return exit_status_;
    ::kill(-pid_, SIGTERM);
    const auto deadline = std::chrono::steady_clock::now() + grace;
    int status = 0;
    while (true) {
      const pid_t done = ::waitpid(pid_, &status, WNOHANG);
      if (done == pid_) break;
      if (std::chrono::steady_clock::now() >= deadline) {
        ::kill(-pid_, SIGKILL);
        ::waitpid(pid_, &status, 0);
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ::kill(-pid_, SIGKILL);  // anything of its group still there
    pid_ = -1;
    exit_status_ = status;
    return status;
  }

  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int exit_status_ = 0;
};

// `rosmaster --core -p PORT` on a free loopback port, with the environment pointing at it.
class RosMaster {
 public:
  explicit RosMaster(const std::filesystem::path& home) : port_(FreeLoopbackPort()) {
    uri_ = "http://127.0.0.1:" + std::to_string(port_) + "/";
    std::filesystem::create_directories(home);
    ::setenv("ROS_MASTER_URI", uri_.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::unsetenv("ROS_HOSTNAME");
    ::setenv("ROS_HOME", home.c_str(), 1);
    process_.Start({"/usr/bin/rosmaster", "--core", "-p", std::to_string(port_)},
                   (home / "rosmaster.log").string());
    // the master answers once its XML-RPC server listens
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!PortAccepts(port_)) {
      if (!process_.running() || std::chrono::steady_clock::now() > deadline) {
        throw std::runtime_error("rosmaster did not start on port " + std::to_string(port_));
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  const std::string& uri() const { return uri_; }
  int port() const { return port_; }
  ChildProcess& process() { return process_; }

 private:
  int port_;
  std::string uri_;
  ChildProcess process_;
};

}  // namespace conchrc::testing

#endif  // CONCHRC_TESTS_BRIDGE_ROS_TEST_ENV_H_
