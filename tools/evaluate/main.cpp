// mmeloc-evaluate: the evaluation. `run` evaluates methods in one process on one
// scenario and prints a table (optionally JSON); `files` does the same on a pad's files (events,
// radar, IMU, ground truth); `suite` runs every scenario of a folder with every method and writes
// docs/results.md, its JSON and its plots; `recording` evaluates the recording of a real-time run
// over DDS (error, latency per stage, CPU and memory per service).
#include "mmeloc/app/main.hpp"

#include <fmt/format.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <array>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#ifdef MMELOC_EVALUATE_PLOTS
#include "mmeloc/evaluate/plots.hpp"
#endif
#include "mmeloc/evaluate/file_inputs.hpp"
#include "mmeloc/evaluate/recorded_run.hpp"
#include "mmeloc/evaluate/report.hpp"
#include "mmeloc/evaluate/results_json.hpp"
#include "mmeloc/evaluate/run.hpp"
#include "mmeloc/evaluate/run_files.hpp"

using namespace mmeloc;
namespace fs = std::filesystem;

namespace {

// A scenario given by name ("indoor_default") is the shipped file of that name.
std::string scenario_path(const std::string& s) {
  if (s.find('/') != std::string::npos || s.ends_with(".yaml")) return s;
  return "config/scenarios/" + s + ".yaml";
}

void write_text(const std::string& file, const std::string& text) {
  if (const fs::path parent = fs::path(file).parent_path(); !parent.empty()) {
    fs::create_directories(parent);
  }
  std::ofstream out(file);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + file);
}

std::string command_line(int argc, char** argv) {
  std::string s = "mmeloc-evaluate";
  for (int i = 1; i < argc; ++i) s += std::string(" ") + argv[i];
  return s;
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M", &tm);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  return app::run_main("mmeloc-evaluate", [&] {
    CLI::App cli{"Evaluate mmE-Loc and the baselines on simulated scenarios, files or recordings"};
    cli.require_subcommand(1);
    std::string root = ".";
    cli.add_option("--root", root, "repository root (configurations are relative to it)");

    evaluate::RunOptions ro;
    std::string scenario = "indoor_default", methods_csv = "mmeloc", json_file;
    bool no_cct = false;
    CLI::App* run = cli.add_subcommand("run", "evaluate methods on one scenario");
    run->add_option("--scenario", scenario, "scenario file or shipped scenario name");
    run->add_option("--method,--methods", methods_csv,
                    "comma-separated methods (mmeloc, mmeloc-fixed, batch-graph, ekf, cct-only, "
                    "gajo-no-cct, event-mono, event-stereo, radar-only) or all");
    run->add_option("--seconds", ro.seconds, "simulated span [s]")->check(CLI::PositiveNumber);
    run->add_option("--start", ro.start_s, "scenario time of the first slice [s]")
        ->check(CLI::NonNegativeNumber);
    run->add_option("--in-view", ro.in_view_margin_px,
                    "start where the drone's true centre stays this many px inside the image "
                    "for the whole span [px]");
    run->add_option("--seed", ro.seed, "world and sensor seed (-1: the configurations')");
    run->add_option("--json", json_file, "write the results as JSON here");
    run->add_flag("--no-cct-stats", no_cct, "skip CCT's recall/precision pass");

    evaluate::FileRunOptions fo;
    std::string files_methods = "mmeloc", files_json, drone_extent;
    CLI::App* files_cmd = cli.add_subcommand(
        "files", "evaluate methods on a pad's files (events, radar, IMU, ground truth)");
    files_cmd
        ->add_option("--events", fo.events_file,
                     "event file: EVT 3.0 / EVT 2.0 RAW, DAT or text 't x y p'")
        ->required();
    auto* uart = files_cmd->add_option("--radar-uart", fo.radar_uart_file,
                                       "TI mmWave UART TLV capture (SDK 3.x demo data port)");
    auto* adc = files_cmd->add_option("--radar-adc", fo.radar_adc_file, "DCA1000 raw ADC .bin");
    uart->excludes(adc);
    files_cmd->add_option("--radar-cfg", fo.radar_cfg,
                          "TI .cfg of the radar capture (default: the radar-driver config's)");
    files_cmd->add_option("--imu", fo.imu_file,
                          "IMU CSV t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz (body frame D; optional)");
    files_cmd
        ->add_option("--truth", fo.truth_file,
                     "ground truth, TUM 'timestamp tx ty tz qx qy qz qw' (s; body origin in W)")
        ->required();
    files_cmd->add_option("--calibration", fo.calibration, "calibration YAML");
    files_cmd->add_option("--tracker-config", fo.tracker_config, "tracker YAML");
    files_cmd->add_option("--optimizer-config", fo.optimizer_config, "optimizer YAML");
    files_cmd->add_option("--events-offset-s", fo.events_offset_s,
                          "added to the event times to put them on the pad clock [s]");
    files_cmd->add_option("--radar-offset-s", fo.radar_offset_s,
                          "pad-clock time of radar frame number 0 [s]");
    files_cmd->add_option("--imu-offset-s", fo.imu_offset_s, "added to the IMU stamps [s]");
    files_cmd->add_option("--truth-offset-s", fo.truth_offset_s, "added to the truth stamps [s]");
    files_cmd
        ->add_option("--seconds", fo.seconds, "evaluate only this span from the first slice [s]")
        ->check(CLI::NonNegativeNumber);
    files_cmd->add_option("--method,--methods", files_methods,
                          "comma-separated methods, or all (every one but event-stereo, which "
                          "needs a second camera)");
    files_cmd->add_option("--drone-extent", drone_extent,
                          "event-mono: the drone's extent X,Y along the image axes [m]");
    files_cmd->add_option("--drone-type", fo.drone_type,
                          "event-mono: a built-in drone type (dji_mini_3_pro, dji_mavic_2, ...)");
    files_cmd->add_option("--name", fo.name,
                          "run name in the table and JSON (default: events stem)");
    files_cmd->add_flag("--allow-decode-errors", fo.allow_decode_issues,
                        "count and skip corrupt event words and UART packets instead of stopping");
    files_cmd->add_option("--json", files_json, "write the results as JSON here");

    std::string scenarios_dir = "config/scenarios", out_md = "docs/results.md", suite_json,
                plots_dir, suite_methods = "all";
    evaluate::RunOptions so;
    CLI::App* suite = cli.add_subcommand("suite", "every scenario x every method, written up");
    suite->add_option("--scenarios-dir", scenarios_dir, "folder of scenario files");
    suite->add_option("--seconds", so.seconds, "simulated span per scenario [s]")
        ->check(CLI::PositiveNumber);
    suite->add_option("--start", so.start_s, "scenario time of the first slice [s]")
        ->check(CLI::NonNegativeNumber);
    suite->add_option("--in-view", so.in_view_margin_px,
                      "per scenario, start where the drone's true centre stays this many px "
                      "inside the image for the whole span [px]");
    suite->add_option("--seed", so.seed, "world and sensor seed (-1: the configurations')");
    suite->add_option("--methods", suite_methods, "comma-separated methods, or all");
    suite->add_option("--out", out_md, "markdown report");
    suite->add_option("--json", suite_json, "write every run's results as JSON here");
#ifdef MMELOC_EVALUATE_PLOTS
    suite->add_option("--plots", plots_dir, "folder for the PNG plots");
#endif
    evaluate::RecordingCommand rc;
    CLI::App* recording = cli.add_subcommand(
        "recording", "evaluate a recording of a real-time run over DDS (mmeloc-recorder)");
    recording->add_option("recording", rc.recording, "bag file, split set or its folder")
        ->required();
    recording->add_option("--pad", rc.pad, "pad to evaluate (default: the only one recorded)");
    recording->add_option("--json", rc.json_file, "write the results as JSON here");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    try {
      ro.methods = evaluate::parse_methods(methods_csv);
      so.methods = evaluate::parse_methods(suite_methods);
      fo.methods = evaluate::parse_methods(files_methods);
      if (files_methods.find("all") != std::string::npos) {
        // A pad's files hold one camera: "all" is what they can run.
        std::erase(fo.methods, std::string("event-stereo"));
      }
      if (!drone_extent.empty()) {
        double x = 0, y = 0;
        char comma = 0, extra = 0;
        if (std::sscanf(drone_extent.c_str(), "%lf %c %lf %c", &x, &comma, &y, &extra) != 3 ||
            comma != ',') {
          throw std::invalid_argument("--drone-extent: expected X,Y in metres, got '" +
                                      drone_extent + "'");
        }
        fo.drone_extent_m = std::array<double, 2>{x, y};
      }
    } catch (const std::invalid_argument& e) {
      std::fprintf(stderr, "mmeloc-evaluate: %s\n", e.what());
      return app::ExitCode::kConfigError;
    }

    if (*files_cmd) {
      fo.root_dir = root;
      evaluate::RunResult r;
      try {
        r = evaluate::run_files(fo);
      } catch (const evaluate::InputFileError& e) {
        std::fprintf(stderr, "mmeloc-evaluate: input error: %s\n", e.what());
        return app::ExitCode::kInputError;
      } catch (const std::invalid_argument& e) {
        std::fprintf(stderr, "mmeloc-evaluate: %s\n", e.what());
        return app::ExitCode::kConfigError;
      }
      std::fputs(evaluate::format_table(r).c_str(), stdout);
      if (!files_json.empty()) {
        write_text(files_json, evaluate::results_json({r}, evaluate::kFilesSource).dump(2) + "\n");
        std::printf("wrote %s\n", files_json.c_str());
      }
      return app::ExitCode::kOk;
    }

    if (*recording) {
      return evaluate::run_recording_command(rc) == 0 ? app::ExitCode::kOk
                                                      : app::ExitCode::kInputError;
    }
    if (*run) {
      ro.scenario_file = scenario_path(scenario);
      ro.root_dir = root;
      ro.cct_stats = !no_cct;
      const evaluate::RunResult r = evaluate::run(ro);
      std::fputs(evaluate::format_table(r).c_str(), stdout);
      if (!json_file.empty()) {
        write_text(json_file, evaluate::results_json({r}).dump(2) + "\n");
        std::printf("wrote %s\n", json_file.c_str());
      }
      return app::ExitCode::kOk;
    }

    // Suite.
    std::vector<std::string> files;
    const fs::path dir = fs::path(root) / scenarios_dir;
    if (!fs::is_directory(dir)) {
      std::fprintf(stderr, "mmeloc-evaluate: no scenario folder %s\n", dir.c_str());
      return app::ExitCode::kConfigError;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == ".yaml") {
        files.push_back((fs::path(scenarios_dir) / e.path().filename()).string());
      }
    }
    std::sort(files.begin(), files.end());
    std::vector<evaluate::RunResult> runs;
    for (const auto& f : files) {
      evaluate::RunOptions o = so;
      o.scenario_file = f;
      o.root_dir = root;
      std::printf("== %s\n", f.c_str());
      std::fflush(stdout);
      runs.push_back(evaluate::run(o));
      std::fputs(evaluate::format_table(runs.back()).c_str(), stdout);
      std::fflush(stdout);
    }

    evaluate::ReportSettings rs;
    rs.command = command_line(argc, argv);
    rs.seconds = so.seconds;
    rs.start_s = so.start_s;
    rs.in_view_margin_px = so.in_view_margin_px;
    rs.seed = so.seed;
    rs.date_utc = utc_now();
    if (std::ifstream load("/proc/loadavg"); load) {
      double l1 = 0, l5 = 0, l15 = 0;
      if (load >> l1 >> l5 >> l15)
        rs.load_average = fmt::format("{:.1f} / {:.1f} / {:.1f}", l1, l5, l15);
    }
#ifdef MMELOC_EVALUATE_PLOTS
    if (!plots_dir.empty()) {
      fs::create_directories(plots_dir);
      const fs::path md_dir = fs::absolute(fs::path(out_md)).parent_path();
      auto rel = [&](const std::string& name) {
        return fs::relative(fs::absolute(fs::path(plots_dir) / name), md_dir).string();
      };
      auto path = [&](const std::string& name) { return (fs::path(plots_dir) / name).string(); };
      const auto indoor = std::find_if(
          runs.begin(), runs.end(), [](const auto& r) { return r.scenario == "indoor_default"; });
      if (indoor != runs.end()) {
        evaluate::plot_error_cdf(*indoor, path("indoor_default_error_cdf.png"));
        rs.plots.emplace_back(rel("indoor_default_error_cdf.png"),
                              "3D error CDF per method, indoor default (simulator)");
        if (indoor->find("mmeloc") != nullptr) {
          evaluate::plot_trajectory(*indoor, "mmeloc", path("indoor_default_trajectory.png"));
          rs.plots.emplace_back(rel("indoor_default_trajectory.png"),
                                "mmE-Loc against the ground truth, top and side view, indoor "
                                "default (simulator)");
        }
        evaluate::plot_latency_cdf(*indoor, path("indoor_default_latency_cdf.png"));
        rs.plots.emplace_back(rel("indoor_default_latency_cdf.png"),
                              "processing latency per output, indoor default (in-process)");
      }
      evaluate::plot_error_vs_distance(runs, path("error_vs_distance.png"));
      rs.plots.emplace_back(rel("error_vs_distance.png"),
                            "mean 3D error against distance, all scenarios pooled (simulator)");
      evaluate::plot_error_vs_speed(runs, path("error_vs_speed.png"));
      rs.plots.emplace_back(rel("error_vs_speed.png"),
                            "mean 3D error against the drone's speed, all scenarios pooled "
                            "(simulator)");
    }
#endif
    write_text(out_md, evaluate::results_markdown(runs, rs));
    std::printf("wrote %s\n", out_md.c_str());
    if (!suite_json.empty()) {
      write_text(suite_json, evaluate::results_json(runs).dump(2) + "\n");
      std::printf("wrote %s\n", suite_json.c_str());
    }
    return app::ExitCode::kOk;
  });
}
