#pragma once
// The airport description (config/airport/*.yaml): which pads exist, which services each runs with
// which configuration, the airport-level services (recorder), DDS discovery (multicast or a Fast
// DDS Discovery Server), Fast DDS statistics and the restart policy. One description drives both
// the native launcher (mmeloc-launch) and the docker-compose generator (mmeloc-launch compose).
//
//   version: 1
//   name: demo
//   domain_id: 0
//   discovery: {mode: multicast}               # or {mode: discovery-server, address: .., port: ..}
//   pad_defaults:
//     pad_config: config/pads/pad_A.yaml       # DDS identity; --pad/--domain override its ids
//     services: [{name: radar-driver}, {name: event-driver}, {name: tracker}, {name: optimizer}]
//   pads:
//     - {id: A, pad_config: config/pads/pad_A.yaml}
//     - {id: B}                                # adding a pad is one line
//   airport_services: [{name: recorder}]
//   security: {dir: deploy/security/out}       # the secure profile: DDS Security for every service

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mmeloc::launcher {

/// Pad id of the services that serve every pad (their health is published as pad "airport").
inline constexpr const char* kAirportPad = "airport";

enum class RestartPolicy {
  kAlways,     ///< restart on any exit (until stopped)
  kOnFailure,  ///< restart on a non-zero exit or a signal; a clean exit 0 is final
  kNever,      ///< never restart; a failure ends the launch with an error
};

struct RestartSettings {
  RestartPolicy policy = RestartPolicy::kOnFailure;
  int max_restarts = 5;            ///< restarts allowed in a row before giving up
  double backoff_initial_s = 0.5;  ///< [s] delay before the first restart, doubled each time
  double backoff_max_s = 10.0;     ///< [s] longest delay
  double stable_after_s = 30.0;    ///< [s] a run this long resets the count and the delay
  double stop_timeout_s = 5.0;     ///< [s] SIGTERM to SIGKILL when stopping
};

enum class DiscoveryMode { kMulticast, kDiscoveryServer };

struct Discovery {
  DiscoveryMode mode = DiscoveryMode::kMulticast;
  std::string address = "127.0.0.1";  ///< discovery-server: where the server listens
  int port = 11811;                   ///< discovery-server: its UDP port
  bool launch_server = true;          ///< discovery-server: start `fastdds discovery` ourselves
};

/// One process to run: a catalogue service of a pad, an airport-level service, or a custom one.
struct ServiceSpec {
  std::string name;        ///< catalogue name (tracker, ...) or a custom name
  std::string pad;         ///< pad id, or kAirportPad
  std::string executable;  ///< program: a build-tree-relative path for catalogue services
                           ///< (resolved against --build-dir), else as given (PATH lookup)
  std::string image_command;           ///< program name inside the container image
  std::vector<std::string> args;       ///< arguments after the program
  std::vector<std::string> files;      ///< configuration files the arguments name
  std::vector<std::string> devices;    ///< device nodes (containers, hardware pads only)
  std::map<std::string, std::string> env;  ///< extra environment of this service
  RestartSettings restart;
  bool catalogue = false;  ///< executable is a build-tree path
  bool dds = true;         ///< a DDS participant (catalogue services; false: e.g. the simulated FC)
  /// Secure profile: args end with `--security-dir <Airport::security_dir>` (compose rewrites the
  /// value to the folder's path inside the container).
  bool secure = false;

  /// "A/tracker", "airport/recorder".
  std::string label() const { return pad + "/" + name; }
};

struct Pad {
  std::string id;
  std::string pad_config;
  std::string calibration;
  bool hardware = false;  ///< real sensors: pass their devices into containers
  std::string host;       ///< compose: the host (edge computer) that runs this pad; "" = any
};

struct Airport {
  std::string source;  ///< file the description came from
  std::string name;
  int domain_id = 0;
  Discovery discovery;
  bool statistics = false;  ///< Fast DDS statistics topics on every participant (Fast DDS Monitor)
  std::string log_dir;      ///< where per-service logs are kept ("" = not kept)
  std::string image = "mmeloc:latest";  ///< compose: the image every service runs
  std::string recordings_dir = "recordings";  ///< recorder output (relative: to the working dir)
  std::string default_pad_config;             ///< pad_defaults.pad_config (airport services)
  /// The secure profile (`security: {dir: ...}`): the folder of deploy/security/make-certs.sh's
  /// files; every catalogue service runs with DDS Security and its own instance's identity and
  /// permissions. Empty: no security.
  std::string security_dir;
  /// [s] between the starts of successive services, in start order (`start_interval_s`; 0: all
  /// at once). The secure profile needs it: Debian's Fast DDS 2.9.1 has a data race in its
  /// SecurityManager (fixed upstream in 2.9.2 / 2.10, eProsima/Fast-DDS#3362) that, when several
  /// secured participants authenticate with one another at the same moment, now and then leaves
  /// a pair that never completes its handshake, so its endpoints never match. Measured with
  /// tests/system/secure-airport on a loaded 2-core machine: 3 of 5 launches had such a pair
  /// with every service started at once, 0 of 6 at 1 s apart.
  double start_interval_s = 0.0;
  RestartSettings restart;
  std::vector<Pad> pads;
  std::vector<ServiceSpec> services;  ///< in start order: airport services first, then per pad

  /// The services of `pads` (all when empty), airport-level ones only if `with_airport`.
  std::vector<ServiceSpec> select(const std::vector<std::string>& pads, bool with_airport) const;
  /// Environment every process of the airport gets (discovery server, statistics).
  std::map<std::string, std::string> environment() const;
};

/// Names of the services the launcher knows how to start (tracker, optimizer, ...).
std::vector<std::string> catalogue_names();

/// Values for `${name}` in service arguments: the description's `vars` give defaults, these
/// override them; a reference to an unknown name is a configuration error.
using Vars = std::map<std::string, std::string>;

/// Reads a description; throws config::ConfigError naming the file, line and key.
Airport load_airport(const std::string& file, const Vars& vars = {});
Airport parse_airport_string(const std::string& text, const std::string& source_name,
                             const Vars& vars = {});

/// The secure profile's files that `services` need and that are not in airport.security_dir
/// (CA certificates, governance, and per instance "<pad>/<service>" its identity certificate, key
/// and signed permissions), as paths. Empty when all are there or security is off.
std::vector<std::string> missing_security_files(const Airport& airport,
                                                const std::vector<ServiceSpec>& services);

/// Where compose mounts the security folder in every container (read-only).
inline constexpr const char* kContainerSecurityDir = "/etc/mmeloc/security";

/// Fast DDS statistics topics enabled by `statistics: true` (FASTDDS_STATISTICS).
std::string statistics_topics();

/// docker-compose.yml text for the selected services (compose file format 3.8).
struct ComposeOptions {
  std::vector<std::string> pads;  ///< empty = every pad
  bool with_airport = true;
  std::string config_dir = "../config";  ///< host path of config/, relative to the compose file
  std::string description_path;          ///< shown in the generated header
};
std::string generate_compose(const Airport& airport, const ComposeOptions& options);

}  // namespace mmeloc::launcher
