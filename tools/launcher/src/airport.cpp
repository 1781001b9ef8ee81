#include "mmeloc/launcher/airport.hpp"

#include "mmeloc/config/reader.hpp"

#include <algorithm>
#include <filesystem>
#include <set>
#include <stdexcept>

namespace mmeloc::launcher {

namespace {

// What the launcher knows of each service: where the build puts it, its default configuration,
// which shared files it takes on its command line, the devices of its sensor.
struct CatalogueEntry {
  const char* name;
  const char* executable;  // relative to the build directory
  const char* command;     // name in the container image (/usr/local/bin)
  const char* config;      // default service YAML
  bool pad_config;         // takes --pad-config
  bool calibration;        // takes --calibration
  bool airport_level;      // serves every pad (health as pad "airport")
  std::vector<std::string> devices;
  bool dds = true;         // a DDS participant: takes --pad/--domain (and --security-dir)
};

const std::vector<CatalogueEntry>& catalogue() {
  static const std::vector<CatalogueEntry> entries{
      {"world-sim", "tools/world-sim/mmeloc-world-sim", "mmeloc-world-sim",
       "config/world-sim/world_sim.yaml", false, false, false, {}},
      // IWR1843BOOST: XDS110 CLI and data ports.
      {"radar-driver", "services/radar-driver/node/mmeloc-radar-driver", "mmeloc-radar-driver",
       "config/radar-driver/radar_driver.yaml", true, false, false,
       {"/dev/ttyACM0", "/dev/ttyACM1"}},
      // Prophesee EVK4 on USB 3.
      {"event-driver", "services/event-driver/node/mmeloc-event-driver", "mmeloc-event-driver",
       "config/event-driver/event_driver.yaml", true, false, false, {"/dev/bus/usb"}},
      {"tracker", "services/tracker/node/mmeloc-tracker", "mmeloc-tracker",
       "config/tracker/tracker.yaml", true, true, false, {}},
      {"optimizer", "services/optimizer/node/mmeloc-optimizer", "mmeloc-optimizer",
       "config/optimizer/optimizer.yaml", true, true, false, {}},
      {"recorder", "services/recorder/node/mmeloc-recorder", "mmeloc-recorder",
       "config/recorder/recorder.yaml", false, false, true, {}},
      // MAVLink to the drone's flight controller (UDP here; a serial port needs its device).
      {"flight-link", "services/flight-link/node/mmeloc-flight-link", "mmeloc-flight-link",
       "config/flight-link/flight_link.yaml", true, false, false, {}},
      // The simulated PX4 on the scenario's drone, for the default scenario (no DDS: MAVLink only).
      {"flight-link-sim-fc", "services/flight-link/node/mmeloc-flight-link-sim-fc",
       "mmeloc-flight-link-sim-fc", "config/flight-link/sim_fc.yaml", false, false, false, {},
       false},
  };
  return entries;
}

const CatalogueEntry* find_entry(const std::string& name) {
  for (const auto& e : catalogue()) {
    if (name == e.name) return &e;
  }
  return nullptr;
}

RestartPolicy parse_policy(const std::string& s) {
  if (s == "always") return RestartPolicy::kAlways;
  if (s == "never") return RestartPolicy::kNever;
  return RestartPolicy::kOnFailure;
}

// Same rule as mmeloc::dds::is_valid_pad_id (partition pad.<id>, Header.pad_id string<16>), kept
// here so that the description library needs no DDS.
bool is_valid_pad_id(const std::string& id) {
  return !id.empty() && id.size() <= 16 && std::all_of(id.begin(), id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-';
  });
}

const std::vector<std::string> kPolicies{"always", "on-failure", "never"};

RestartSettings parse_restart(const config::Reader& r, const RestartSettings& base) {
  RestartSettings s = base;
  if (r.has("policy")) s.policy = parse_policy(r.choice("policy", kPolicies));
  s.max_restarts = r.optional<int>("max_restarts", base.max_restarts, {0, 1000});
  s.backoff_initial_s =
      r.optional<double>("backoff_initial_s", base.backoff_initial_s, {0.0, 3600.0}, "s");
  s.backoff_max_s = r.optional<double>("backoff_max_s", base.backoff_max_s, {0.0, 3600.0}, "s");
  s.stable_after_s = r.optional<double>("stable_after_s", base.stable_after_s, {0.0, 86400.0}, "s");
  s.stop_timeout_s = r.optional<double>("stop_timeout_s", base.stop_timeout_s, {0.1, 600.0}, "s");
  if (s.backoff_max_s < s.backoff_initial_s) {
    r.fail("backoff_max_s", "must not be shorter than backoff_initial_s");
  }
  return s;
}

// A service entry (mapping) of a pad or of the airport.
struct ServiceEntry {
  std::string name;
  std::optional<std::string> config;
  std::optional<std::string> executable;
  std::optional<std::vector<std::string>> args;  // replaces the catalogue's arguments
  std::vector<std::string> extra_args;           // appended
  std::optional<config::Reader> restart;
  std::map<std::string, std::string> env;
};

std::vector<ServiceEntry> parse_service_entries(const std::vector<config::Reader>& items) {
  std::vector<ServiceEntry> out;
  std::set<std::string> seen;
  for (const auto& r : items) {
    ServiceEntry e;
    e.name = r.required<std::string>("name");
    if (!seen.insert(e.name).second) r.fail("name", "service '" + e.name + "' listed twice");
    if (r.has("config")) e.config = r.required<std::string>("config");
    if (r.has("executable")) e.executable = r.required<std::string>("executable");
    if (r.has("args")) e.args = r.sequence<std::string>("args");
    if (r.has("extra_args")) e.extra_args = r.sequence<std::string>("extra_args");
    e.restart = r.optional_section("restart");
    for (const auto& kv : r.optional_sections("env")) {
      e.env[kv.required<std::string>("name")] = kv.required<std::string>("value");
    }
    if (!find_entry(e.name) && !e.executable) {
      r.fail("name", "unknown service '" + e.name +
                         "' (not in the catalogue, and no 'executable' given)");
    }
    out.push_back(std::move(e));
  }
  return out;
}

ServiceSpec make_spec(const ServiceEntry& e, const std::string& pad, const Pad* pad_info,
                      const Airport& airport, const config::Reader& where) {
  ServiceSpec s;
  s.name = e.name;
  s.pad = pad;
  s.restart = e.restart ? parse_restart(*e.restart, airport.restart) : airport.restart;
  s.env = e.env;
  const CatalogueEntry* entry = find_entry(e.name);
  if (entry && e.executable) {
    where.fail("executable", "service '" + e.name + "' is in the catalogue; give no executable");
  }
  if (entry) {
    if (entry->airport_level != (pad == kAirportPad)) {
      where.fail("name", "service '" + e.name + "' belongs " +
                             (entry->airport_level ? "to airport_services" : "to a pad"));
    }
    s.catalogue = true;
    s.executable = entry->executable;
    s.image_command = entry->command;
    const std::string cfg = e.config.value_or(entry->config);
    s.files.push_back(cfg);
    if (e.args) {
      s.args = *e.args;
    } else if (entry->airport_level) {
      // The recorder reads every pad (pad.*) on the airport's domain, into one bag per run.
      s.args = {"record", "--config", cfg, "--pad-config", airport.default_pad_config,
                "--domain", std::to_string(airport.domain_id), "-o",
                airport.recordings_dir + "/" + airport.name + ".bag"};
      s.files.push_back(airport.default_pad_config);
    } else {
      s.args = {"--config", cfg};
      if (entry->pad_config) {
        s.args.insert(s.args.end(), {"--pad-config", pad_info->pad_config});
        s.files.push_back(pad_info->pad_config);
      }
      if (entry->calibration) {
        s.args.insert(s.args.end(), {"--calibration", pad_info->calibration});
        s.files.push_back(pad_info->calibration);
      }
      if (entry->dds) {
        s.args.insert(s.args.end(), {"--pad", pad, "--domain", std::to_string(airport.domain_id)});
      }
    }
    s.dds = entry->dds;
    if (pad_info && pad_info->hardware) s.devices = entry->devices;
  } else {
    s.executable = *e.executable;
    s.image_command = *e.executable;
    s.args = e.args.value_or(std::vector<std::string>{});
    if (e.config) s.files.push_back(*e.config);
  }
  s.args.insert(s.args.end(), e.extra_args.begin(), e.extra_args.end());
  return s;
}

// Replaces each ${name} in `arg` by its value.
std::string substitute(const std::string& arg, const Vars& vars, const config::Reader& where) {
  std::string out;
  std::size_t pos = 0;
  while (true) {
    const std::size_t open = arg.find("${", pos);
    if (open == std::string::npos) break;
    const std::size_t close = arg.find('}', open);
    if (close == std::string::npos) where.fail("", "unterminated ${ in argument '" + arg + "'");
    const std::string name = arg.substr(open + 2, close - open - 2);
    const auto it = vars.find(name);
    if (it == vars.end()) where.fail("", "argument '" + arg + "' uses ${" + name + "}, not in vars");
    out += arg.substr(pos, open - pos) + it->second;
    pos = close + 1;
  }
  return out + arg.substr(pos);
}

Airport parse(config::Document& doc, const Vars& overrides) {
  const config::Reader r = doc.root();
  const int version = r.required<int>("version", {1, 1000});
  if (version != 1) r.fail("version", "expected version 1, got " + std::to_string(version));
  Airport a;
  a.source = doc.source_name();
  a.name = r.required<std::string>("name");
  a.domain_id = r.required<int>("domain_id", {0, 232});
  a.statistics = r.optional<bool>("statistics", false);
  a.log_dir = r.optional<std::string>("log_dir", "");
  a.start_interval_s = r.optional<double>("start_interval_s", 0.0, {0.0, 60.0});
  a.image = r.optional<std::string>("image", "mmeloc:latest");
  if (auto d = r.optional_section("discovery")) {
    const std::string mode = d->choice("mode", {"multicast", "discovery-server"});
    a.discovery.mode =
        mode == "multicast" ? DiscoveryMode::kMulticast : DiscoveryMode::kDiscoveryServer;
    if (a.discovery.mode == DiscoveryMode::kDiscoveryServer) {
      a.discovery.address = d->required<std::string>("address");
      a.discovery.port = d->optional<int>("port", 11811, {1, 65535});
      a.discovery.launch_server = d->optional<bool>("launch_server", true);
    }
  }
  if (auto rs = r.optional_section("restart")) a.restart = parse_restart(*rs, a.restart);
  Vars vars;
  for (const auto& v : r.optional_sections("vars")) {
    vars[v.required<std::string>("name")] = v.required<std::string>("value");
  }
  for (const auto& [k, v] : overrides) {
    if (!vars.count(k)) r.fail("vars", "--var " + k + ": no such variable in the description");
    vars[k] = v;
  }

  a.recordings_dir = r.optional<std::string>("recordings_dir", "recordings");
  if (a.recordings_dir.empty()) r.fail("recordings_dir", "must not be empty");
  const config::Reader defaults = r.section("pad_defaults");
  const std::string default_pad_config = defaults.required<std::string>("pad_config");
  a.default_pad_config = default_pad_config;
  const std::string default_calibration = defaults.required<std::string>("calibration");
  const bool default_hardware = defaults.optional<bool>("hardware", false);
  const auto default_services = parse_service_entries(defaults.sections("services"));

  if (a.discovery.mode == DiscoveryMode::kDiscoveryServer && a.discovery.launch_server) {
    ServiceSpec server;
    server.name = "discovery-server";
    server.pad = kAirportPad;
    server.executable = "fastdds";  // Debian's fastdds-tools
    server.image_command = "fastdds";
    server.args = {"discovery", "-i", "0", "-l", a.discovery.address, "-p",
                   std::to_string(a.discovery.port)};
    server.restart = a.restart;
    server.restart.policy = RestartPolicy::kAlways;
    a.services.push_back(std::move(server));
  }
  const auto airport_items = r.optional_sections("airport_services");
  for (const auto& e : parse_service_entries(airport_items)) {
    a.services.push_back(make_spec(e, kAirportPad, nullptr, a, r));
  }

  std::set<std::string> ids;
  for (const auto& p : r.sections("pads")) {
    Pad pad;
    pad.id = p.required<std::string>("id");
    if (!is_valid_pad_id(pad.id) || pad.id == kAirportPad) {
      p.fail("id", "'" + pad.id + "' is not a pad id (1-16 of [A-Za-z0-9_-], not 'airport')");
    }
    if (!ids.insert(pad.id).second) p.fail("id", "pad '" + pad.id + "' listed twice");
    pad.pad_config = p.optional<std::string>("pad_config", default_pad_config);
    pad.calibration = p.optional<std::string>("calibration", default_calibration);
    pad.hardware = p.optional<bool>("hardware", default_hardware);
    pad.host = p.optional<std::string>("host", "");
    const auto entries =
        p.has("services") ? parse_service_entries(p.sections("services")) : default_services;
    a.pads.push_back(pad);
    for (const auto& e : entries) a.services.push_back(make_spec(e, pad.id, &a.pads.back(), a, p));
  }
  if (auto sec = r.optional_section("security")) {
    a.security_dir = substitute(sec->required<std::string>("dir"), vars, *sec);
    if (a.security_dir.empty()) sec->fail("dir", "must not be empty (omit `security` for none)");
  }
  for (auto& s : a.services) {
    for (auto& arg : s.args) arg = substitute(arg, vars, r);
    // Every mmE-Loc service takes --security-dir (the recorder on its record sub-command, which
    // its arguments end in); custom programs and the discovery server know nothing of it.
    if (!a.security_dir.empty() && s.catalogue && s.dds) {
      s.args.insert(s.args.end(), {"--security-dir", a.security_dir});
      s.secure = true;
    }
  }
  doc.finish();
  return a;
}

}  // namespace

std::vector<std::string> catalogue_names() {
  std::vector<std::string> names;
  for (const auto& e : catalogue()) names.emplace_back(e.name);
  return names;
}

Airport load_airport(const std::string& file, const Vars& vars) {
  config::Document doc = config::Document::load_file(file);
  return parse(doc, vars);
}

Airport parse_airport_string(const std::string& text, const std::string& source_name,
                             const Vars& vars) {
  config::Document doc = config::Document::load_string(text, source_name);
  return parse(doc, vars);
}

std::vector<ServiceSpec> Airport::select(const std::vector<std::string>& only_pads,
                                         bool with_airport) const {
  for (const auto& p : only_pads) {
    if (std::none_of(pads.begin(), pads.end(), [&](const Pad& x) { return x.id == p; })) {
      throw std::invalid_argument("pad '" + p + "' is not in " + source);
    }
  }
  std::vector<ServiceSpec> out;
  for (const auto& s : services) {
    const bool airport_level = s.pad == kAirportPad;
    if (airport_level ? with_airport
                      : only_pads.empty() || std::find(only_pads.begin(), only_pads.end(),
                                                       s.pad) != only_pads.end()) {
      out.push_back(s);
    }
  }
  return out;
}

std::vector<std::string> missing_security_files(const Airport& airport,
                                                const std::vector<ServiceSpec>& services) {
  std::vector<std::string> missing;
  if (airport.security_dir.empty()) return missing;
  const std::filesystem::path dir(airport.security_dir);
  auto need = [&](const std::string& name) {
    const std::filesystem::path p = dir / name;
    if (!std::filesystem::is_regular_file(p) &&
        std::find(missing.begin(), missing.end(), p.string()) == missing.end()) {
      missing.push_back(p.string());
    }
  };
  for (const char* shared : {"identity_ca.pem", "permissions_ca.pem", "governance.p7s"}) need(shared);
  for (const auto& s : services) {
    if (!s.secure) continue;
    const std::string instance = s.pad + "_" + s.name;  // make-certs.sh's file naming
    need("identity_" + instance + ".pem");
    need("identity_" + instance + ".key");
    need("permissions_" + instance + ".p7s");
  }
  return missing;
}

std::string statistics_topics() {
  return "HISTORY_LATENCY_TOPIC;NETWORK_LATENCY_TOPIC;PUBLICATION_THROUGHPUT_TOPIC;"
         "SUBSCRIPTION_THROUGHPUT_TOPIC;RTPS_SENT_TOPIC;RTPS_LOST_TOPIC;HEARTBEAT_COUNT_TOPIC;"
         "ACKNACK_COUNT_TOPIC;NACKFRAG_COUNT_TOPIC;GAP_COUNT_TOPIC;DATA_COUNT_TOPIC;"
         "RESENT_DATAS_TOPIC;SAMPLE_DATAS_TOPIC;PDP_PACKETS_TOPIC;EDP_PACKETS_TOPIC;"
         "DISCOVERY_TOPIC;PHYSICAL_DATA_TOPIC";
}

std::map<std::string, std::string> Airport::environment() const {
  std::map<std::string, std::string> env;
  if (discovery.mode == DiscoveryMode::kDiscoveryServer) {
    // Fast DDS turns every participant with simple discovery into a client of these servers
    // (position in the list = server id).
    env["ROS_DISCOVERY_SERVER"] = discovery.address + ":" + std::to_string(discovery.port);
  }
  if (statistics) env["FASTDDS_STATISTICS"] = statistics_topics();
  return env;
}

}  // namespace mmeloc::launcher
