#pragma once
/// @file
/// The evaluation's results as JSON, with the stable field names documented in
/// tools/evaluate/README.md (other tools and CI compare runs by them; they change only with
/// kRunJsonVersion).

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>
#include <vector>

#include "mmeloc/evaluate/run.hpp"

namespace mmeloc::evaluate {

inline constexpr int kRunJsonVersion = 1;

/// A latency distribution's fields: latency_{mean,p50,p99,max}_ms, and its count under
/// `count_key` unless that is empty (methods: "latency_count"; a recording's stages: "count").
nlohmann::json latency_json(const LatencyStats& latency, std::string_view count_key);

/// One method of one run: evaluation::to_json(error) (count, mean_error_m, median_error_m,
/// p90_error_m, max_error_m, rmse_m, mean_abs_error_axis_m, rmse_axis_m) plus outputs,
/// predictions, unaligned, updates_per_s, latency_{mean,p50,p99,max}_ms, cpu_cores, rss_mb and,
/// for methods fed by CCT, event_recall, event_precision, radar_recall, radar_precision.
nlohmann::json method_json(const MethodResult& m, const RunResult& run);

/// One run: scenario, scenario_file, seconds, start_s, seed, inputs {slices, scans, events,
/// radar_points, measurements, imu_samples}, cct {...} (null when not available, with
/// cct_unavailable giving the reason when there is one), files {role: path} (file runs only),
/// wall_s, rss_mb, methods {name: ...}.
nlohmann::json run_json(const RunResult& run);

inline constexpr const char* kSimulatorSource = "in-process simulator (mmeloc-evaluate)";
inline constexpr const char* kFilesSource = "files (mmeloc-evaluate files)";

/// A whole document: {"version", "source", "runs": [run_json...]}.
nlohmann::json results_json(const std::vector<RunResult>& runs,
                            const std::string& source = kSimulatorSource);

/// A fixed-width text table of a run (one line per method), for the terminal.
std::string format_table(const RunResult& run);

}  // namespace mmeloc::evaluate
