#pragma once
/// @file
/// The file-based evaluation ("On recordings and files"): the methods of run.hpp on
/// files from a real pad (or any source), through the same engine (engine.hpp) as the simulator
/// run. Inputs (file_inputs.hpp): events, radar (UART capture or DCA1000 raw + .cfg), IMU CSV
/// (optional), ground truth (TUM), the calibration and the tracker / optimizer configurations;
/// all on one pad clock, each with an offset for formats without absolute time.
///
/// Feeding is the simulator run's: 1 ms slices (event_driver.yaml slice_us) delivered at their
/// end, scans once complete (stamp + frame period), merged in that order; the inputs end with the
/// last slice (scans completing after it are not played). CCT's recall and precision need the
/// simulator's labels and are reported as unavailable.

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "mmeloc/evaluate/run.hpp"

namespace mmeloc::evaluate {

struct FileRunOptions {
  std::string events_file;      ///< required
  std::string radar_uart_file;  ///< one of these two is required
  std::string radar_adc_file;   ///< DCA1000 raw .bin
  /// The TI .cfg of the radar capture (frame period; DCA1000: layout and chain). Empty: the
  /// radar-driver configuration's chirp_cfg.
  std::string radar_cfg;
  std::string imu_file;    ///< optional
  std::string truth_file;  ///< required
  double events_offset_s = 0.0, radar_offset_s = 0.0, imu_offset_s = 0.0, truth_offset_s = 0.0;
  /// [s] > 0: evaluate only this much from the first slice on.
  double seconds = 0.0;
  std::vector<std::string> methods = {"mmeloc"};
  /// event-mono's drone extent [m] along the image x and y axes (the physical span of rotors and
  /// body; CCT's box share applies as for the simulator), or a built-in drone type
  /// (scenario::builtin_drone_names()). Needed only with event-mono.
  std::optional<std::array<double, 2>> drone_extent_m;
  std::string drone_type;
  std::string name;  ///< run name in the table and JSON (empty: the events file's stem)
  bool allow_decode_issues = false;  ///< count and skip event decode / UART parse defects
  std::string calibration = "config/calibration/pad_default.yaml";
  std::string tracker_config = "config/tracker/tracker.yaml";
  std::string optimizer_config = "config/optimizer/optimizer.yaml";
  std::string event_driver_config = "config/event-driver/event_driver.yaml";
  std::string radar_driver_config = "config/radar-driver/radar_driver.yaml";
  /// Relative configuration paths are relative to this folder (the repository root); the data
  /// files are taken as given.
  std::string root_dir = ".";
};

/// Runs the evaluation on the files. RunResult: scenario = name, scenario_file = the events
/// file, seconds = the span played, start_s = the first slice's start [s, pad clock], seed -1,
/// cct.available false (with the reason), files = each input's role and path. Throws
/// InputFileError for a bad data file, config::ConfigError for a bad configuration,
/// std::invalid_argument for a bad option (unknown method, event-mono without extent, ...).
RunResult run_files(const FileRunOptions& options);

}  // namespace mmeloc::evaluate
