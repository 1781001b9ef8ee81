#pragma once
/// @file
/// The over-DDS way of the evaluation: what a recording of a real-time run holds, as
/// plain data (DroneLocation outputs with their stage stamps, the simulator's GroundTruth,
/// ServiceHealth reports), and its metrics: 3D error against the recorded ground truth (aligned by
/// the outputs' own stamps), updates per second, end-to-end and per-stage latency from the stage
/// stamps of the message Header (idl/Header.idl), CPU and resident memory per service from their
/// health reports. DDS-free; recording_reader.hpp fills it from a recording.

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "mmeloc/evaluate/run.hpp"  // LatencyStats
#include "mmeloc/evaluation/metrics.hpp"
#include "mmeloc/evaluation/trajectory.hpp"

namespace mmeloc::evaluate {

/// Host CLOCK_MONOTONIC stage stamps of one output (Header t_*_ns; 0 = not stamped).
struct StageStamps {
  std::int64_t source_complete_ns = 0, driver_out_ns = 0, tracker_in_ns = 0, tracker_out_ns = 0,
               optimizer_in_ns = 0, optimizer_out_ns = 0;
  /// Every stage stamped, in order: an output triggered by a measurement (predictions are not).
  bool complete() const;
};

struct RecordedLocation {
  std::int64_t stamp_ns = 0;  ///< [ns] pad clock, the time the estimate refers to
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool has_position = false;  ///< not Initialising or Lost
  StageStamps stages;
};

struct RecordedHealth {
  std::string instance;       ///< e.g. "A/tracker" (unique in the airport)
  std::int64_t stamp_ns = 0;  ///< [ns] host monotonic time of the report
  double cpu_cores = 0.0;     ///< [cores] since the previous report
  std::uint64_t rss_bytes = 0, peak_rss_bytes = 0;
};

/// One pad's share of a recording.
struct RecordedRun {
  std::string source;  ///< the recording's path, for the report
  std::string pad;
  evaluation::Trajectory truth;                         ///< GroundTruth p_W, stamp order
  std::vector<RecordedLocation> locations;              ///< DroneLocation, arrival order
  std::vector<RecordedHealth> health;                   ///< ServiceHealth of the pad's services
  std::map<std::string, std::uint64_t> topic_messages;  ///< per topic, this pad
  std::uint64_t missing = 0;      ///< samples the recorder logged as missing (all topics)
  std::uint64_t undecodable = 0;  ///< samples that did not decode as their topic's type
};

struct RecordingEvalOptions {
  evaluation::AlignmentParams alignment;
  /// [s] health reports are counted from this long after the first output (the report then
  /// covers a second of real work) to the last output: start-up and the idle tail are excluded.
  double health_settle_s = 1.0;
};

/// One pipeline stage's latency: `from` stamp to `to` stamp of every complete output.
struct StageLatency {
  std::string name;  ///< "driver", "dds driver->tracker", "tracker", "dds tracker->optimizer",
                     ///< "optimizer"
  LatencyStats latency;
};

struct ServiceUsage {
  std::string instance;
  std::size_t reports = 0;                           ///< health reports in the window
  double cpu_cores_mean = 0.0, cpu_cores_max = 0.0;  ///< [cores]
  double rss_mb = 0.0;                               ///< [MiB] largest resident set in the window
  double peak_rss_mb = 0.0;  ///< [MiB] largest peak resident set reported (start-up included)
};

struct RecordingResult {
  std::string source, pad;
  std::size_t outputs = 0;      ///< DroneLocation samples
  std::size_t predictions = 0;  ///< of which without a triggering measurement (not stage-stamped)
  std::size_t scored = 0;       ///< with a position, aligned to the truth
  std::size_t unaligned = 0;    ///< with a position, outside the truth's span or in a gap
  evaluation::ErrorStats error;
  double truth_span_s = 0.0;   ///< [s] sensor time covered by the recorded ground truth
  double updates_per_s = 0.0;  ///< [Hz] scored outputs per second of truth_span_s
  LatencyStats latency;        ///< end to end: source complete -> optimizer out
  std::vector<StageLatency> stages;
  std::vector<ServiceUsage> services;  ///< by instance name
  double cpu_cores = 0.0;              ///< [cores] sum of the services' means
  double rss_mb = 0.0;                 ///< [MiB] sum of the services' largest resident sets
  std::map<std::string, std::uint64_t> topic_messages;
  std::uint64_t missing = 0, undecodable = 0;
};

RecordingResult evaluate_recorded(const RecordedRun& run, const RecordingEvalOptions& options = {});

/// {"source", "pad", "outputs", "predictions", "scored", "unaligned", error fields
/// (evaluation::to_json), "truth_span_s", "updates_per_s", "latency_{mean,p50,p99,max}_ms",
/// "stages": {name: {count, latency_*_ms}}, "cpu_cores", "rss_mb",
/// "services": {instance: {reports, cpu_cores, cpu_cores_max, rss_mb, peak_rss_mb}},
/// "topics": {topic: messages}, "missing", "undecodable"}.
nlohmann::json recording_json(const RecordingResult& r);
/// The terminal summary (several lines), ending with the goals for a real-time run
/// (latency p50 <= 1 ms and p99 <= 2 ms, >= 1000 located updates per second, all services under
/// half a core and 120 MB resident), each met or missed by how much.
std::string format_recording(const RecordingResult& r);

/// Command line of `mmeloc-evaluate recording`.
struct RecordingCommand {
  std::string recording;  ///< bag file, split set or folder
  std::string pad;        ///< empty: the only pad with DroneLocation
  std::string json_file;  ///< empty: none
};
/// Reads, evaluates and prints; writes the JSON when asked. 0, or 1 with the reason on stderr
/// when the recording cannot be evaluated or the JSON cannot be written.
int run_recording_command(const RecordingCommand& command);

}  // namespace mmeloc::evaluate
