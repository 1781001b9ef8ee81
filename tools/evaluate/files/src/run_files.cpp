#include "mmeloc/evaluate/run_files.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "mmeloc/evaluate/engine.hpp"
#include "mmeloc/evaluate/file_inputs.hpp"
#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/scenario/drone_model.hpp"
#include "mmeloc/stats/stats.hpp"

namespace mmeloc::evaluate {
namespace {

namespace fs = std::filesystem;
namespace ed = mmeloc::event_driver;
namespace rd = mmeloc::radar_driver;

std::string resolve(const std::string& root, const std::string& path) {
  if (path.empty() || fs::path(path).is_absolute() || root.empty() || root == ".") return path;
  return (fs::path(root) / path).string();
}

std::int64_t to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// The pad's files: event slices and radar scans merged in the order the tracker node receives
// them (tracker_eval::simulate_inputs' order: a scan before the slice during which it completes,
// i.e. once stamp + period <= the slice's end), the IMU CSV and the TUM truth.
class FileInputSource final : public InputSource {
 public:
  FileInputSource(EventFileInput& events, RadarFileInput& radar,
                  std::vector<optimizer::ImuSample> imu, evaluation::Trajectory truth,
                  double seconds)
      : events_(events),
        radar_(radar),
        imu_(std::move(imu)),
        truth_(std::move(truth)),
        limit_us_(seconds > 0 ? std::llround(seconds * 1e6) : 0) {}

  // One camera: event-stereo is refused by the engine (has_second_camera() is false).
  void play(const SliceFn& on_slice, const ScanFn& on_scan, const SliceFn& /*second*/) override {
    const std::int64_t period_ns = radar_.period_ns();
    bool have_scan = radar_.next(scan_);
    events_.play([&](std::int64_t b, std::int64_t e, std::span<const ed::Event> ev) {
      if (first_us_ < 0) first_us_ = b;
      if (limit_us_ > 0 && e > first_us_ + limit_us_) return false;
      while (have_scan && scan_.stamp_ns + period_ns <= e * 1000) {
        on_scan(scan_.stamp_ns, scan_.points);
        have_scan = radar_.next(scan_);
      }
      on_slice(b, e, ev);
      last_us_ = e;
      return true;
    });
    // Scans completing after the last slice are outside the evaluated span.
    while (have_scan) {
      ++scans_after_;
      have_scan = radar_.next(scan_);
    }
  }

  std::optional<optimizer::ImuSample> next_imu(std::int64_t t_ns) override {
    if (next_ >= imu_.size() || imu_[next_].stamp_ns > t_ns) return std::nullopt;
    return imu_[next_++];
  }

  evaluation::Trajectory truth() override { return truth_; }

  double span_s() const override {
    return first_us_ >= 0 && last_us_ > first_us_ ? static_cast<double>(last_us_ - first_us_) * 1e-6
                                                  : 0.0;
  }
  std::int64_t first_us() const { return first_us_; }

 private:
  EventFileInput& events_;
  RadarFileInput& radar_;
  std::vector<optimizer::ImuSample> imu_;
  std::size_t next_ = 0;
  evaluation::Trajectory truth_;
  std::int64_t limit_us_;
  rd::RadarFrame scan_;
  std::int64_t first_us_ = -1, last_us_ = -1;
  std::uint64_t scans_after_ = 0;
};

}  // namespace

RunResult run_files(const FileRunOptions& o) {
  using Clock = std::chrono::steady_clock;
  const auto wall_start = Clock::now();
  const std::vector<std::string> methods = validated_methods(o.methods);
  if (o.events_file.empty()) throw std::invalid_argument("no events file given (--events)");
  if (o.radar_uart_file.empty() == o.radar_adc_file.empty()) {
    throw std::invalid_argument(
        "give one radar capture: --radar-uart FILE or --radar-adc FILE (with --radar-cfg)");
  }
  if (o.truth_file.empty()) throw std::invalid_argument("no ground truth given (--truth)");
  if (std::find(methods.begin(), methods.end(), "event-stereo") != methods.end()) {
    throw std::invalid_argument(
        "event-stereo needs a second camera's events; the file-based run reads one camera "
        "(run it on the simulator: mmeloc-evaluate run --methods event-stereo)");
  }

  const std::string& root = o.root_dir;
  EngineSetup setup;
  setup.methods = methods;
  setup.tracker = tracker::load_params(resolve(root, o.tracker_config));
  setup.optimizer = optimizer::load_params(resolve(root, o.optimizer_config));
  setup.calibration = geometry::load_calibration(resolve(root, o.calibration));
  const Eigen::Matrix3d R_EW = setup.calibration.T_WE.linear().transpose();
  if (o.drone_extent_m) {
    const auto [x, y] = *o.drone_extent_m;
    if (!(x > 0.0 && y > 0.0 && x < 10.0 && y < 10.0)) {
      throw std::invalid_argument("drone extent must be two lengths in (0, 10) m");
    }
    setup.mono = drone_extent(x, y);
  } else if (!o.drone_type.empty()) {
    const auto model = scenario::builtin_drone(o.drone_type);
    if (!model) {
      std::string names;
      for (const auto& n : scenario::builtin_drone_names())
        names += (names.empty() ? "" : ", ") + n;
      throw std::invalid_argument("unknown drone type '" + o.drone_type + "' (known: " + names +
                                  ")");
    }
    setup.mono = drone_extent(*model, R_EW);
  } else if (std::find(methods.begin(), methods.end(), "event-mono") != methods.end()) {
    throw std::invalid_argument(
        "event-mono needs the drone's extent: --drone-extent X,Y (metres) or --drone-type NAME");
  }

  const ed::EventDriverParams eparams =
      ed::load_event_driver_params(resolve(root, o.event_driver_config));
  EventFileOptions eo;
  eo.path = o.events_file;
  eo.offset_us = std::llround(o.events_offset_s * 1e6);
  eo.slice_us = eparams.slice_us;
  eo.allow_decode_issues = o.allow_decode_issues;
  EventFileInput events(eo);

  const rd::RadarDriverConfig rcfg =
      rd::load_radar_driver_config(resolve(root, o.radar_driver_config));
  RadarFileOptions ro;
  ro.kind = o.radar_uart_file.empty() ? RadarFileKind::kDca1000 : RadarFileKind::kUart;
  ro.path = o.radar_uart_file.empty() ? o.radar_adc_file : o.radar_uart_file;
  ro.chirp_cfg = o.radar_cfg.empty() ? resolve(root, rcfg.chirp_cfg) : o.radar_cfg;
  ro.processing = resolve(root, rcfg.processing);
  ro.antennas = setup.calibration.radar;
  ro.offset_ns = to_ns(o.radar_offset_s);
  ro.allow_parse_errors = o.allow_decode_issues;
  RadarFileInput radar(ro);

  std::vector<optimizer::ImuSample> imu;
  if (!o.imu_file.empty()) imu = read_imu_csv(o.imu_file, to_ns(o.imu_offset_s));
  evaluation::Trajectory truth = read_truth_tum(o.truth_file, to_ns(o.truth_offset_s));

  RunResult result;
  result.scenario = o.name.empty() ? fs::path(o.events_file).stem().string() : o.name;
  result.scenario_file = o.events_file;
  result.seed = -1;
  result.files.emplace_back("events", o.events_file);
  if (!o.radar_uart_file.empty()) result.files.emplace_back("radar_uart", o.radar_uart_file);
  if (!o.radar_adc_file.empty()) result.files.emplace_back("radar_adc", o.radar_adc_file);
  result.files.emplace_back("radar_cfg", ro.chirp_cfg);
  if (!o.imu_file.empty()) result.files.emplace_back("imu", o.imu_file);
  result.files.emplace_back("truth", o.truth_file);
  result.files.emplace_back("calibration", resolve(root, o.calibration));

  FileInputSource source(events, radar, std::move(imu), std::move(truth), o.seconds);
  setup.start_ns = 0;  // sensor time starts with the first input
  run_methods(setup, source, result);
  result.seconds = source.span_s();
  result.start_s = source.first_us() >= 0 ? static_cast<double>(source.first_us()) * 1e-6 : 0.0;
  result.cct.unavailable_reason = "files carry no per-event or per-point labels";
  // Outputs outside the truth are counted as unaligned; none inside it at all is a clock problem.
  const double t0 = result.start_s, t1 = result.start_s + result.seconds;
  const double g0 = static_cast<double>(result.truth.front().stamp_ns) * 1e-9;
  const double g1 = static_cast<double>(result.truth.back().stamp_ns) * 1e-9;
  if (result.slices > 0 && (g1 < t0 || g0 > t1)) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  ": covers %.6f .. %.6f s on the pad clock, the event slices %.6f .. %.6f s: no "
                  "overlap (expected one pad clock; check the --*-offset-s options)",
                  g0, g1, t0, t1);
    throw InputFileError(o.truth_file + buf);
  }

  result.rss_mb =
      static_cast<double>(stats::read_process_usage().peak_rss_bytes) / (1024.0 * 1024.0);
  result.wall_s = std::chrono::duration<double>(Clock::now() - wall_start).count();
  return result;
}

}  // namespace mmeloc::evaluate
