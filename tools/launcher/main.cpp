// mmeloc-launch: runs an airport description (config/airport/*.yaml) natively, every service of
// the chosen pads as its own process, kept up and stopped together; or writes the same airport
// as a docker-compose file.
//
//   mmeloc-launch run config/airport/demo.yaml [--pads A,B] [--duration S] [--log-dir DIR]
//   mmeloc-launch print config/airport/demo.yaml          # the commands, without running them
//   mmeloc-launch compose config/airport/demo.yaml -o deploy/docker-compose.yml
#include "mmeloc/app/main.hpp"
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/launcher/airport.hpp"
#include "mmeloc/launcher/supervisor.hpp"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>

namespace fs = std::filesystem;
namespace launcher = mmeloc::launcher;
using mmeloc::app::ExitCode;

namespace {

// The build directory this program was built in (<build>/tools/launcher/mmeloc-launch).
fs::path own_build_dir() {
  std::error_code ec;
  const fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec) return "build";
  return self.parent_path().parent_path().parent_path();
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-launch", [&] {
    CLI::App cli{"Run an mmE-Loc airport description natively, or generate its docker-compose file"};
    cli.require_subcommand(1);
    std::string description;
    std::vector<std::string> pads;
    bool no_airport = false;
    std::string build_dir = own_build_dir().string();
    std::string log_dir;
    double duration_s = 0.0;
    double sim_start_delay_s = 4.0;
    double start_interval_s = -1.0;  // < 0: the description's start_interval_s
    std::string output;
    std::string config_dir = "../config";

    std::vector<std::string> var_args;
    auto add_common = [&](CLI::App* sub) {
      sub->add_option("--var", var_args, "NAME=VALUE for ${NAME} in the description's arguments");
      sub->add_option("description", description, "airport description YAML")
          ->required()
          ->check(CLI::ExistingFile);
      sub->add_option("--pads", pads, "only these pads (default: every pad)")->delimiter(',');
      sub->add_flag("--no-airport-services", no_airport, "leave out the airport-level services");
    };
    CLI::App* run = cli.add_subcommand("run", "start the services and keep them up");
    add_common(run);
    run->add_option("--build-dir", build_dir, "build tree with the service programs");
    run->add_option("--log-dir", log_dir, "keep each service's log here (overrides log_dir)");
    run->add_option("--sim-start-delay", sim_start_delay_s,
                    "[s] simulated sources start scenario time 0 this long after the launch")
        ->check(CLI::Range(0.0, 600.0));
    run->add_option("--start-interval", start_interval_s,
                    "[s] between successive service starts (overrides start_interval_s); the "
                    "simulated sources' scenario time 0 moves back by the whole stagger")
        ->check(CLI::Range(0.0, 60.0));
    run->add_option("--duration", duration_s, "stop everything after S seconds (0 = until signalled)")
        ->check(CLI::Range(0.0, 1e7));
    CLI::App* print = cli.add_subcommand("print", "print the commands and environment, run nothing");
    add_common(print);
    print->add_option("--build-dir", build_dir, "build tree with the service programs");
    CLI::App* compose = cli.add_subcommand("compose", "write the airport as docker-compose YAML");
    add_common(compose);
    compose->add_option("-o,--output", output, "file to write (default: standard output)");
    compose->add_option("--config-dir", config_dir,
                        "host path of config/ as the compose file sees it");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    launcher::Vars vars;
    for (const auto& v : var_args) {
      const auto eq = v.find('=');
      if (eq == std::string::npos || eq == 0) {
        std::fprintf(stderr, "mmeloc-launch: --var %s: expected NAME=VALUE\n", v.c_str());
        return ExitCode::kConfigError;
      }
      vars[v.substr(0, eq)] = v.substr(eq + 1);
    }
    const launcher::Airport airport = launcher::load_airport(description, vars);
    std::vector<launcher::ServiceSpec> services;
    try {
      services = airport.select(pads, !no_airport);
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "mmeloc-launch: --pads: %s\n", e.what());
      return ExitCode::kConfigError;
    }

    if (*compose) {
      launcher::ComposeOptions options{.pads = pads, .with_airport = !no_airport,
                                       .config_dir = config_dir, .description_path = description};
      const std::string text = launcher::generate_compose(airport, options);
      if (output.empty()) {
        std::cout << text;
      } else {
        std::ofstream out(output);
        out << text;
        if (!out) {
          std::fprintf(stderr, "mmeloc-launch: cannot write %s\n", output.c_str());
          return ExitCode::kRuntimeError;
        }
      }
      return ExitCode::kOk;
    }
    if (*print) {
      for (const auto& [k, v] : airport.environment()) std::printf("export %s='%s'\n", k.c_str(), v.c_str());
      for (const auto& s : services) {
        std::printf("%s:", s.label().c_str());
        for (const auto& [k, v] : s.env) std::printf(" %s=%s", k.c_str(), v.c_str());
        std::printf(" %s", launcher::resolve_executable(s, build_dir).c_str());
        for (const auto& a : s.args) std::printf(" %s", a.c_str());
        std::printf("\n");
      }
      return ExitCode::kOk;
    }
    // The secure profile refuses to start anything without every instance's certificates (each
    // service would also refuse on its own, one restart loop at a time).
    if (const auto missing = launcher::missing_security_files(airport, services); !missing.empty()) {
      std::fprintf(stderr,
                   "mmeloc-launch: %s: security.dir '%s' lacks %zu file(s) the secure profile "
                   "needs, first %s (make them with: bash deploy/security/make-certs.sh --out %s "
                   "--pads '<the pads>')\n",
                   description.c_str(), airport.security_dir.c_str(), missing.size(),
                   missing.front().c_str(), airport.security_dir.c_str());
      for (const auto& m : missing) std::fprintf(stderr, "  missing: %s\n", m.c_str());
      return ExitCode::kConfigError;
    }
    launcher::SupervisorOptions options;
    options.build_dir = build_dir;
    options.log_dir = log_dir.empty() ? airport.log_dir : log_dir;
    options.duration_s = duration_s;
    options.env = airport.environment();
    options.start_interval_s = start_interval_s >= 0 ? start_interval_s : airport.start_interval_s;
    // One pad clock for the simulated sources: scenario time 0 is due `sim_start_delay_s` after
    // the last service has been started, for all of them (app::kSimEpochVariable), whenever
    // each has started and matched.
    const double stagger_s =
        options.start_interval_s * static_cast<double>(services.empty() ? 0 : services.size() - 1);
    const auto epoch_ns = std::chrono::duration_cast<std::chrono::nanoseconds>(
                              std::chrono::system_clock::now().time_since_epoch())
                              .count() +
                          static_cast<std::int64_t>((sim_start_delay_s + stagger_s) * 1e9);
    options.env[mmeloc::app::kSimEpochVariable] = std::to_string(epoch_ns);
    return static_cast<ExitCode>(launcher::supervise(services, options));
  });
}
