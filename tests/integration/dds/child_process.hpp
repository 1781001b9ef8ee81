#pragma once
// A child process for the DDS tests: spawned with posix_spawn, stopped with SIGTERM, its exit
// waited for with a timeout through a pidfd (no polling loop, no sleeps).

#include <poll.h>
#include <spawn.h>
#include <sys/syscall.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <optional>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

extern char** environ;

namespace mmeloc::dds::test {

class ChildProcess {
 public:
  explicit ChildProcess(const std::vector<std::string>& argv) {
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (const std::string& a : argv) {
      args.push_back(const_cast<char*>(a.c_str()));
    }
    args.push_back(nullptr);
    if (const int rc = posix_spawn(&pid_, args[0], nullptr, nullptr, args.data(), environ);
        rc != 0) {
      throw std::system_error(rc, std::generic_category(), "posix_spawn " + argv[0]);
    }
    pidfd_ = static_cast<int>(syscall(SYS_pidfd_open, pid_, 0));
    if (pidfd_ < 0) {
      const int err = errno;
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
      throw std::system_error(err, std::generic_category(), "pidfd_open");
    }
  }

  ~ChildProcess() {
    if (!exit_code_) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
    close(pidfd_);
  }

  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits up to `timeout` for the child to exit. Its exit code (128 + signal if killed by one),
  /// or nullopt if still running.
  std::optional<int> wait_for_exit(std::chrono::milliseconds timeout) {
    if (exit_code_) {
      return exit_code_;
    }
    pollfd fd{pidfd_, POLLIN, 0};
    if (poll(&fd, 1, static_cast<int>(timeout.count())) <= 0) {
      return std::nullopt;
    }
    int status = 0;
    if (waitpid(pid_, &status, 0) != pid_) {
      throw std::system_error(errno, std::generic_category(), "waitpid");
    }
    exit_code_ = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return exit_code_;
  }

  /// SIGTERM, then waits up to `timeout`; a child that does not stop by then is killed and -1
  /// returned.
  int terminate(std::chrono::milliseconds timeout) {
    if (!exit_code_) {
      kill(pid_, SIGTERM);
    }
    if (auto code = wait_for_exit(timeout)) {
      return *code;
    }
    kill(pid_, SIGKILL);
    wait_for_exit(std::chrono::milliseconds(5000));
    return -1;
  }

  pid_t pid() const { return pid_; }

 private:
  pid_t pid_ = -1;
  int pidfd_ = -1;
  std::optional<int> exit_code_;
};

}  // namespace mmeloc::dds::test
