#include "mmeloc/launcher/supervisor.hpp"

#include "mmeloc/app/main.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <string_view>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <memory>
#include <optional>
#include <stdexcept>
#include <system_error>

namespace mmeloc::launcher {

namespace {

using Clock = std::chrono::steady_clock;

std::string wall_time() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%H:%M:%S", &tm);
  return buf;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    return std::string("killed by signal ") + std::to_string(WTERMSIG(status)) + " (" +
           strsignal(WTERMSIG(status)) + ")";
  }
  return "ended (status " + std::to_string(status) + ")";
}

struct Child {
  ServiceSpec spec;
  std::filesystem::path program;
  pid_t pid = -1;
  int out_fd = -1;  // read end of the child's stdout + stderr
  std::string partial;
  std::unique_ptr<std::ofstream> log;
  int starts = 0;
  int failures_in_row = 0;  // failures since the last stable run
  Clock::time_point started_at{};
  std::optional<Clock::time_point> restart_at;
  bool done = false;    // finished for good (clean exit, given up, or stopped)
  bool killed = false;  // needed SIGKILL when stopping
  // A peer's request: stopped to be started again whatever its exit status.
  bool restart_requested = false;
  int peer_restarts = 0;
  std::optional<Clock::time_point> kill_at;  // SIGKILL then, if a requested stop hangs
};

class Supervisor {
 public:
  Supervisor(const std::vector<ServiceSpec>& services, const SupervisorOptions& options)
      : options_(options) {
    for (const auto& s : services) {
      Child c;
      c.spec = s;
      c.program = resolve_executable(s, options.build_dir);
      children_.push_back(std::move(c));
    }
  }

  int run() {
    for (auto& c : children_) {
      if (c.spec.catalogue && access(c.program.c_str(), X_OK) != 0) {
        note("cannot run " + c.spec.label() + ": " + c.program.string() +
             " is missing (not built?)");
        return 2;
      }
    }
    if (!options_.log_dir.empty()) {
      std::filesystem::create_directories(options_.log_dir);
      for (auto& c : children_) {
        const auto file = options_.log_dir / (c.spec.pad + "_" + c.spec.name + ".log");
        c.log = std::make_unique<std::ofstream>(file, std::ios::app);
      }
    }
    setup_signals();
    if (options_.duration_s > 0) {
      duration_end_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                         std::chrono::duration<double>(options_.duration_s));
    }
    char apart[48] = "";
    if (options_.start_interval_s > 0) {
      std::snprintf(apart, sizeof apart, " %.1f s apart", options_.start_interval_s);
    }
    note("starting " + std::to_string(children_.size()) + " services" + apart);
    // The first service now, the others scheduled as if restarting (the loop starts them when
    // due, draining output meanwhile).
    const auto now = Clock::now();
    for (std::size_t i = 0; i < children_.size(); ++i) {
      if (i == 0 || options_.start_interval_s <= 0) {
        start(children_[i]);
      } else {
        children_[i].restart_at =
            now + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
                      options_.start_interval_s * static_cast<double>(i)));
      }
    }
    loop();
    restore_signals();
    int status = failed_ ? 1 : 0;
    for (const auto& c : children_) {
      if (c.killed) status = 1;
    }
    note(std::string("all services stopped") + (status == 0 ? "" : " (with errors)"));
    return status;
  }

 private:
  void note(const std::string& text) {
    std::printf("[launch %s] %s\n", wall_time().c_str(), text.c_str());
    std::fflush(stdout);
  }

  void note(Child& c, const std::string& text) {
    note(c.spec.label() + ": " + text);
    if (c.log) *c.log << "--- launch " << wall_time() << ": " << text << std::endl;
  }

  void setup_signals() {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    sigaddset(&set, SIGCHLD);
    if (sigprocmask(SIG_BLOCK, &set, &previous_mask_) != 0) {
      throw std::system_error(errno, std::generic_category(), "sigprocmask");
    }
    signal_fd_ = signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
    if (signal_fd_ < 0) throw std::system_error(errno, std::generic_category(), "signalfd");
  }

  void restore_signals() {
    close(signal_fd_);
    sigprocmask(SIG_SETMASK, &previous_mask_, nullptr);
  }

  void start(Child& c) {
    int fds[2];
    if (pipe2(fds, O_CLOEXEC) != 0) {
      throw std::system_error(errno, std::generic_category(), "pipe2");
    }
    std::vector<std::string> argv_s{c.program.string()};
    argv_s.insert(argv_s.end(), c.spec.args.begin(), c.spec.args.end());
    std::vector<char*> argv;
    for (auto& a : argv_s) argv.push_back(a.data());
    argv.push_back(nullptr);
    std::map<std::string, std::string> env = options_.env;
    for (const auto& [k, v] : c.spec.env) env[k] = v;
    env[app::kStartNumberVariable] = std::to_string(c.starts + 1);

    const pid_t pid = fork();
    if (pid < 0) throw std::system_error(errno, std::generic_category(), "fork");
    if (pid == 0) {
      // Child: own process group (a terminal's Ctrl-C reaches the launcher only, which stops the
      // services in order), output into the pipe, signals unblocked again, then the program.
      setpgid(0, 0);
      dup2(fds[1], STDOUT_FILENO);
      dup2(fds[1], STDERR_FILENO);
      sigset_t none;
      sigemptyset(&none);
      sigprocmask(SIG_SETMASK, &none, nullptr);
      for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
      execvp(argv[0], argv.data());
      std::fprintf(stderr, "mmeloc-launch: cannot execute %s: %s\n", argv[0], strerror(errno));
      _exit(127);
    }
    setpgid(pid, pid);  // also here, so that kill(-pid) works even before the child ran
    close(fds[1]);
    fcntl(fds[0], F_SETFL, O_NONBLOCK);
    c.pid = pid;
    c.out_fd = fds[0];
    c.partial.clear();
    c.started_at = Clock::now();
    c.restart_at.reset();
    ++c.starts;
    std::string cmd = c.program.string();
    for (const auto& a : c.spec.args) cmd += " " + a;
    note(c, "start #" + std::to_string(c.starts) + " (pid " + std::to_string(pid) + "): " + cmd);
  }

  void emit_line(Child& c, const std::string& line) {
    std::printf("[%s] %s\n", c.spec.label().c_str(), line.c_str());
    if (c.log) *c.log << line << '\n';
    const std::string_view prefix = app::kRestartPeerLine;
    if (line.compare(0, prefix.size(), prefix) == 0) restart_peer(c, line.substr(prefix.size()));
  }

  // A service whose security handshake with `label` keeps stalling, although it restarted itself,
  // asks for that peer to be restarted: the stuck participant may be the peer's.
  void restart_peer(Child& from, const std::string& label) {
    if (stopping_) return;
    constexpr int kMaxPeerRestarts = 2;  // per service and launch: beyond, it is not the race
    for (auto& p : children_) {
      if (p.spec.label() != label) continue;
      if (p.pid <= 0 || p.restart_requested) return;
      if (p.peer_restarts >= kMaxPeerRestarts) {
        note(p, "not restarted at " + from.spec.label() + "'s request: already restarted " +
                    std::to_string(kMaxPeerRestarts) + " times so");
        return;
      }
      ++p.peer_restarts;
      p.restart_requested = true;
      kill(-p.pid, SIGTERM);
      p.kill_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                     std::chrono::duration<double>(p.spec.restart.stop_timeout_s));
      note(p, "restarting at " + from.spec.label() +
                  "'s request: their security handshake keeps stalling");
      return;
    }
    note(from, "asks for a restart of " + label + ", which this launch does not run");
  }

  // Reads what the child wrote; closes the pipe at end of file.
  void read_output(Child& c) {
    char buf[8192];
    for (;;) {
      const ssize_t n = read(c.out_fd, buf, sizeof buf);
      if (n > 0) {
        c.partial.append(buf, static_cast<std::size_t>(n));
        std::size_t pos;
        while ((pos = c.partial.find('\n')) != std::string::npos) {
          emit_line(c, c.partial.substr(0, pos));
          c.partial.erase(0, pos + 1);
        }
        continue;
      }
      if (n < 0 && (errno == EAGAIN || errno == EINTR)) break;
      // End of file (or an error): the child and everything it started have closed it.
      if (!c.partial.empty()) emit_line(c, c.partial);
      c.partial.clear();
      close(c.out_fd);
      c.out_fd = -1;
      break;
    }
    std::fflush(stdout);
    if (c.log) c.log->flush();
  }

  void on_exit(Child& c, int status) {
    if (c.out_fd >= 0) read_output(c);  // what it wrote last, before the exit note
    c.pid = -1;
    const bool clean = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    note(c, describe_status(status));
    if (stopping_) {
      c.done = true;
      return;
    }
    const RestartSettings& r = c.spec.restart;
    if (c.restart_requested) {
      c.restart_requested = false;
      c.kill_at.reset();
      c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(r.backoff_initial_s));
      note(c, "starting again, as a peer asked");
      return;
    }
    if (clean && r.policy != RestartPolicy::kAlways) {
      c.done = true;  // finished its work
      return;
    }
    if (!clean && r.policy == RestartPolicy::kNever) {
      give_up(c, "failed and its restart policy is never");
      return;
    }
    if (clean) {
      // policy always, and the program finished its work: run it again, not as a failure.
      c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(r.backoff_initial_s));
      note(c, "finished; policy always: running it again");
      return;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) {
      give_up(c, "configuration or command-line error (exit 2): a restart would fail the same way");
      return;
    }
    const double ran_s = std::chrono::duration<double>(Clock::now() - c.started_at).count();
    if (ran_s >= r.stable_after_s) c.failures_in_row = 0;
    if (c.failures_in_row >= r.max_restarts) {
      give_up(c, "still failing after " + std::to_string(r.max_restarts) + " restarts");
      return;
    }
    const double delay_s =
        std::min(r.backoff_max_s, r.backoff_initial_s * std::pow(2.0, c.failures_in_row));
    ++c.failures_in_row;
    c.restart_at = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(delay_s));
    char text[96];
    std::snprintf(text, sizeof text, "restart %d of %d in %.2f s", c.failures_in_row,
                  r.max_restarts, delay_s);
    note(c, text);
  }

  void give_up(Child& c, const std::string& why) {
    c.done = true;
    failed_ = true;
    note(c, "cannot be kept up: " + why + "; stopping the airport");
    begin_stop();
  }

  void begin_stop() {
    if (stopping_) return;
    stopping_ = true;
    double timeout_s = 0.1;
    // Reverse start order: consumers and airport services go after the sources.
    for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
      it->restart_at.reset();
      if (it->pid > 0) {
        kill(-it->pid, SIGTERM);
        timeout_s = std::max(timeout_s, it->spec.restart.stop_timeout_s);
      } else {
        it->done = true;
      }
    }
    kill_at_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                  std::chrono::duration<double>(timeout_s));
  }

  void handle_signals() {
    signalfd_siginfo info;
    while (read(signal_fd_, &info, sizeof info) == static_cast<ssize_t>(sizeof info)) {
      if (info.ssi_signo == SIGCHLD) continue;  // reaped below
      note(std::string("received ") + strsignal(static_cast<int>(info.ssi_signo)) +
           ": stopping every service");
      begin_stop();
    }
    for (;;) {
      int status = 0;
      const pid_t pid = waitpid(-1, &status, WNOHANG);
      if (pid <= 0) break;
      for (auto& c : children_) {
        if (c.pid == pid) on_exit(c, status);
      }
    }
  }

  bool all_done() const {
    return std::all_of(children_.begin(), children_.end(), [](const Child& c) {
      return c.pid < 0 && c.out_fd < 0 && (c.done || !c.restart_at);
    });
  }

  void loop() {
    while (!all_done()) {
      auto now = Clock::now();
      std::optional<Clock::time_point> next;
      auto consider = [&](Clock::time_point t) { next = next ? std::min(*next, t) : t; };
      for (const auto& c : children_) {
        if (c.restart_at) consider(*c.restart_at);
        if (c.kill_at) consider(*c.kill_at);
      }
      if (duration_end_ && !stopping_) consider(*duration_end_);
      if (stopping_ && kill_at_) consider(*kill_at_);

      std::vector<pollfd> fds{{signal_fd_, POLLIN, 0}};
      std::vector<Child*> owners{nullptr};
      for (auto& c : children_) {
        if (c.out_fd >= 0) {
          fds.push_back({c.out_fd, POLLIN, 0});
          owners.push_back(&c);
        }
      }
      int timeout_ms = -1;
      if (next) {
        const auto ms = std::chrono::ceil<std::chrono::milliseconds>(*next - now).count();
        timeout_ms = static_cast<int>(std::clamp<long long>(ms, 0, 24LL * 3600 * 1000));
      }
      const int n = poll(fds.data(), fds.size(), timeout_ms);
      if (n < 0 && errno != EINTR) throw std::system_error(errno, std::generic_category(), "poll");
      for (std::size_t i = 1; i < fds.size(); ++i) {
        if (fds[i].revents != 0 && owners[i]->out_fd >= 0) read_output(*owners[i]);
      }
      if (fds[0].revents != 0) handle_signals();

      now = Clock::now();
      if (duration_end_ && !stopping_ && now >= *duration_end_) {
        note("duration reached: stopping every service");
        begin_stop();
      }
      if (stopping_ && kill_at_ && now >= *kill_at_) {
        for (auto& c : children_) {
          if (c.pid > 0) {
            note(c, "did not stop in time: SIGKILL");
            kill(-c.pid, SIGKILL);
            c.killed = true;
          }
        }
        kill_at_.reset();
      }
      for (auto& c : children_) {
        if (c.kill_at && now >= *c.kill_at && c.pid > 0) {
          note(c, "did not stop in time for its restart: SIGKILL");
          kill(-c.pid, SIGKILL);
          c.kill_at.reset();
        }
        if (c.restart_at && !stopping_ && now >= *c.restart_at) start(c);
      }
    }
  }

  SupervisorOptions options_;
  std::vector<Child> children_;
  int signal_fd_ = -1;
  sigset_t previous_mask_{};
  bool stopping_ = false;
  bool failed_ = false;
  std::optional<Clock::time_point> duration_end_;
  std::optional<Clock::time_point> kill_at_;
};

}  // namespace

std::filesystem::path resolve_executable(const ServiceSpec& s,
                                         const std::filesystem::path& build_dir) {
  if (s.catalogue) return build_dir / s.executable;
  return s.executable;  // a path, or a name looked up in PATH by execvp
}

int supervise(const std::vector<ServiceSpec>& services, const SupervisorOptions& options) {
  Supervisor supervisor(services, options);
  return supervisor.run();
}

}  // namespace mmeloc::launcher
