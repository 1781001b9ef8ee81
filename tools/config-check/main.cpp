// mmeloc-config-check: validates configuration files the way the services load them, so a file
// can be checked before deployment. Exit 0 if every file given is valid, 2 (with the error) if not.
#include "mmeloc/app/main.hpp"
#include "mmeloc/geometry/calibration.hpp"

#include <CLI/CLI.hpp>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-config-check", [&] {
    CLI::App cli{"Validate mmE-Loc configuration files"};
    std::vector<std::string> calibrations;
    cli.add_option("--calibration", calibrations, "calibration YAML (config/calibration/*.yaml)")
        ->check(CLI::ExistingFile);
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<mmeloc::app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    for (const auto& f : calibrations) {
      const auto c = mmeloc::geometry::load_calibration(f);
      std::printf("%s: calibration ok (%dx%d, fx %.2f px, %zu virtual radar elements)\n",
                  f.c_str(), c.camera.width, c.camera.height, c.camera.fx,
                  c.radar.virtual_array().size());
    }
    return mmeloc::app::ExitCode::kOk;
  });
}
