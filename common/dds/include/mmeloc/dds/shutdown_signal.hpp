#pragma once
// Clean shutdown on SIGINT / SIGTERM without globals and without polling: the signals are blocked
// in the constructing thread (and so in every thread it starts later) and read from a signalfd by
// one watcher thread, which wakes every wait() / wait_for().
//
// Construct it first in main(), before any other thread exists (DDS participants start threads),
// so that no thread is left with the signals unblocked:
//
//   int main(int argc, char** argv) {
//     mmeloc::dds::ShutdownSignal shutdown;
//     ... build the core, wire DDS ...
//     shutdown.wait();
//   }

#include <chrono>
#include <condition_variable>
#include <csignal>
#include <mutex>
#include <thread>

namespace mmeloc::dds {

class ShutdownSignal {
 public:
  /// Blocks SIGINT and SIGTERM in the calling thread and starts the watcher. Throws
  /// std::system_error if the signalfd cannot be created.
  ShutdownSignal();
  /// Stops the watcher and restores the calling thread's signal mask.
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  /// Blocks until a signal arrived or request() was called.
  void wait() const;
  /// Like wait(), at most `timeout`. True when shutdown was requested.
  bool wait_for(std::chrono::nanoseconds timeout) const;
  /// Like wait(), until `deadline`. True when shutdown was requested.
  bool wait_until(std::chrono::steady_clock::time_point deadline) const;
  bool requested() const;
  /// Requests shutdown from inside the program (e.g. a fatal error in a worker).
  void request();
  /// Requests shutdown and asks to be started again: the program ends with ExitCode::kRestart,
  /// which the launcher's and compose's on-failure policies restart (a stalled DDS handshake).
  /// Does nothing once shutdown was requested (a signal's stop stays a stop).
  void request_restart();
  bool restart_requested() const;
  /// The signal that requested shutdown, 0 if none (request() or not requested).
  int signal_number() const;

 private:
  void watch();

  mutable std::mutex mutex_;
  mutable std::condition_variable requested_cv_;
  bool requested_ = false;
  bool restart_ = false;
  int signal_number_ = 0;
  sigset_t previous_mask_{};
  int signal_fd_ = -1;
  int stop_fd_ = -1;  // eventfd that stops the watcher
  std::thread watcher_;
};

}  // namespace mmeloc::dds
