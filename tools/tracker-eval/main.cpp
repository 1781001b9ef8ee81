// mmeloc-tracker-eval: runs the simulated event camera and radar over a scenario through the CCT
// tracker core (as the tracker node feeds it) and prints, from the simulators' labels, recall and
// precision of the drone's events and radar points, the box-centre error against the projected
// true centre, the tracked fraction and the landing track's id switches.
// Exit codes: 0 ok; 2 bad command line or configuration; 1 runtime failure.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "mmeloc/app/main.hpp"
#include "mmeloc/tracker_eval/evaluation.hpp"

using mmeloc::app::ExitCode;

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-tracker-eval", [&] {
    CLI::App cli{"Evaluate CCT on a simulated scenario against the simulators' labels"};
    mmeloc::tracker_eval::EvalOptions o;
    o.root_dir = MMELOC_SOURCE_DIR;
    cli.add_option("--scenario", o.scenario_file, "scenario YAML (name or path)")->required();
    cli.add_option("--seconds", o.seconds, "simulated span [s]")->check(CLI::Range(0.01, 600.0));
    cli.add_option("--start", o.start_s, "scenario time of the first slice [s]");
    cli.add_option("--seed", o.seed, "seed (default: the driver configurations')");
    cli.add_option("--warmup", o.warmup_s, "acquisition time excluded from tracking figures [s]");
    bool list_encounters = false;
    double in_view_margin = -1.0;
    cli.add_flag("--encounters", list_encounters,
                 "list each distractor's closest image approach to the drone, then evaluate");
    cli.add_option("--in-view", in_view_margin,
                   "start at the first time the drone stays this many px inside the image for "
                   "the whole span (overrides --start)");
    cli.add_option("--tracker-config", o.tracker_config, "tracker YAML");
    cli.add_option("--event-driver-config", o.event_driver_config, "event-driver YAML");
    cli.add_option("--radar-driver-config", o.radar_driver_config, "radar-driver YAML");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    // A bare scenario name means the shipped file.
    if (o.scenario_file.find('/') == std::string::npos &&
        o.scenario_file.find(".yaml") == std::string::npos) {
      o.scenario_file = "config/scenarios/" + o.scenario_file + ".yaml";
    }
    if (list_encounters) {
      for (const auto& e : mmeloc::tracker_eval::encounters(o, 0.0, 1e9)) {
        std::printf("encounter           %s %d: %.1f px at %.2f s\n", e.kind.c_str(), e.id,
                    e.distance_px, e.t_s);
      }
    }
    if (in_view_margin >= 0.0) {
      o.start_s = mmeloc::tracker_eval::find_in_view_window(o, o.seconds, in_view_margin, 0.0, 1e9);
      if (o.start_s < 0) {
        std::fprintf(stderr, "mmeloc-tracker-eval: the drone never stays in view that long\n");
        return ExitCode::kConfigError;
      }
      std::printf("window              from %.2f s (drone %.0f px inside the image)\n", o.start_s,
                  in_view_margin);
    }
    const auto r = mmeloc::tracker_eval::evaluate(o);
    std::fputs(mmeloc::tracker_eval::format_report(r).c_str(), stdout);
    return ExitCode::kOk;
  });
}
