#include <poll.h>
#include <pthread.h>
#include <sys/eventfd.h>
#include <sys/signalfd.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <mmeloc/dds/shutdown_signal.hpp>
#include <system_error>

namespace mmeloc::dds {

namespace {

sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

[[noreturn]] void throw_errno(const char* what) {
  throw std::system_error(errno, std::generic_category(), what);
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_signals();
  if (const int rc = pthread_sigmask(SIG_BLOCK, &set, &previous_mask_); rc != 0) {
    throw std::system_error(rc, std::generic_category(), "pthread_sigmask");
  }
  signal_fd_ = signalfd(-1, &set, SFD_CLOEXEC);
  if (signal_fd_ < 0) {
    pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
    throw_errno("signalfd");
  }
  stop_fd_ = eventfd(0, EFD_CLOEXEC);
  if (stop_fd_ < 0) {
    close(signal_fd_);
    pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
    throw_errno("eventfd");
  }
  watcher_ = std::thread([this] { watch(); });
}

ShutdownSignal::~ShutdownSignal() {
  const std::uint64_t one = 1;
  if (write(stop_fd_, &one, sizeof one) != static_cast<ssize_t>(sizeof one)) {
    // Cannot happen for an eventfd below its maximum; the join below would then hang, so abort.
    std::terminate();
  }
  watcher_.join();
  close(stop_fd_);
  close(signal_fd_);
  // A signal that arrives after this point gets its default action again.
  pthread_sigmask(SIG_SETMASK, &previous_mask_, nullptr);
}

void ShutdownSignal::watch() {
  pollfd fds[2] = {{signal_fd_, POLLIN, 0}, {stop_fd_, POLLIN, 0}};
  for (;;) {
    if (poll(fds, 2, -1) < 0) {
      if (errno == EINTR) {
        continue;
      }
      request();  // cannot watch any more: fail safe by shutting down
      return;
    }
    if ((fds[1].revents & POLLIN) != 0) {
      return;
    }
    if ((fds[0].revents & POLLIN) != 0) {
      signalfd_siginfo info{};
      if (read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
        {
          std::lock_guard<std::mutex> lock(mutex_);
          requested_ = true;
          if (signal_number_ == 0) {
            signal_number_ = static_cast<int>(info.ssi_signo);
          }
        }
        requested_cv_.notify_all();
      }
    }
  }
}

void ShutdownSignal::wait() const {
  std::unique_lock<std::mutex> lock(mutex_);
  requested_cv_.wait(lock, [&] { return requested_; });
}

bool ShutdownSignal::wait_for(std::chrono::nanoseconds timeout) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return requested_cv_.wait_for(lock, timeout, [&] { return requested_; });
}

bool ShutdownSignal::wait_until(std::chrono::steady_clock::time_point deadline) const {
  std::unique_lock<std::mutex> lock(mutex_);
  return requested_cv_.wait_until(lock, deadline, [&] { return requested_; });
}

bool ShutdownSignal::requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return requested_;
}

void ShutdownSignal::request() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
  }
  requested_cv_.notify_all();
}

void ShutdownSignal::request_restart() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (requested_) return;  // a stop was asked for first: it stays a stop
    requested_ = true;
    restart_ = true;
  }
  requested_cv_.notify_all();
}

bool ShutdownSignal::restart_requested() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return restart_;
}

int ShutdownSignal::signal_number() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return signal_number_;
}

}  // namespace mmeloc::dds
