#pragma once
// Runs services as child processes and keeps them up: each in its own process group, its stdout
// and stderr read line by line, printed with a "[pad/service]" prefix and kept in a log file;
// a crashed service is restarted after a back-off that doubles up to a limit; SIGINT / SIGTERM
// (or the end of --duration) stops every service with SIGTERM, then SIGKILL after its timeout.
//
// One thread: a poll() loop over a signalfd (SIGINT, SIGTERM, SIGCHLD) and the children's pipes,
// its timeout the next restart or stop deadline. No sleeping, no polling of children.

#include <filesystem>
#include <map>
#include <mmeloc/launcher/airport.hpp>
#include <string>
#include <vector>

namespace mmeloc::launcher {

struct SupervisorOptions {
  std::filesystem::path build_dir;              ///< where catalogue executables are
  std::filesystem::path log_dir;                ///< per-service log files; empty = none
  double duration_s = 0.0;                      ///< [s] stop everything after this; 0 = run on
  double start_interval_s = 0.0;                ///< [s] between successive first starts
  std::map<std::string, std::string> env;       ///< added to every child's environment
};

/// Exit status of a launch: 0 when every service ran (or finished) cleanly and stopped when asked,
/// 1 when a service could not be kept up (restarts exhausted, a configuration error, a failure
/// under policy never) or did not stop cleanly, 2 when a program is missing.
int supervise(const std::vector<ServiceSpec>& services, const SupervisorOptions& options);

/// The program a service runs (catalogue services: under build_dir).
std::filesystem::path resolve_executable(const ServiceSpec& s,
                                         const std::filesystem::path& build_dir);

}  // namespace mmeloc::launcher
