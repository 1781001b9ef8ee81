#pragma once
/// @file
/// Test double for the IWR1843's CLI port: a pseudo-terminal whose slave device the code under
/// test opens as its serial port, and a thread on the master side that answers like the mmWave
/// SDK demo. Shared by the radar-driver's unit and start-up tests (one copy, one behaviour).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <algorithm>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace mmeloc::test_support {

/// The master side of a pseudo-terminal; `slave` is empty when none could be made (skip then).
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) return;
    slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
  Pty(const Pty&) = delete;
  Pty& operator=(const Pty&) = delete;

  /// One line (without "\n"), or what arrived before `timeout_ms` of silence.
  std::string read_line(int timeout_ms) {
    std::string s;
    char c = 0;
    pollfd p{master, POLLIN, 0};
    while (poll(&p, 1, timeout_ms) > 0 && ::read(master, &c, 1) == 1) {
      if (c == '\n') return s;
      s += c;
    }
    return s;
  }
  void write(const std::string& s) {
    if (::write(master, s.data(), s.size()) != static_cast<ssize_t>(s.size())) {
      ADD_FAILURE() << "short write to the pseudo-terminal";
    }
  }
};

/// The demo's CLI in its own thread: echoes each command, answers "Error -1" to the commands
/// named in `refuse` and "Done" to the others, each followed by the prompt, until sensorStart,
/// a refusal or `silence_ms` without a command (the sender gave up).
class FakeRadarCli {
 public:
  FakeRadarCli(Pty& pty, std::vector<std::string> refuse, int silence_ms = 2000)
      : pty_(pty), refuse_(std::move(refuse)), silence_ms_(silence_ms), thread_([this] { run(); }) {}
  ~FakeRadarCli() {
    if (thread_.joinable()) thread_.join();
  }
  FakeRadarCli(const FakeRadarCli&) = delete;
  FakeRadarCli& operator=(const FakeRadarCli&) = delete;

  /// What the sensor received, once it has stopped answering.
  const std::vector<std::string>& received() {
    if (thread_.joinable()) thread_.join();
    return received_;
  }

 private:
  void run() {
    for (;;) {
      const std::string cmd = pty_.read_line(silence_ms_);
      if (cmd.empty()) return;
      received_.push_back(cmd);
      const std::string name = cmd.substr(0, cmd.find(' '));
      const bool refused = std::find(refuse_.begin(), refuse_.end(), name) != refuse_.end();
      pty_.write(cmd + "\r\n" + (refused ? "Error -1" : "Done") + "\r\nmmwDemo:/>");
      if (refused || name == "sensorStart") return;
    }
  }
  Pty& pty_;
  std::vector<std::string> refuse_;
  int silence_ms_;
  std::vector<std::string> received_;
  std::thread thread_;
};

}  // namespace mmeloc::test_support
