#include "mmeloc/evaluate/results_json.hpp"

#include <fmt/format.h>

#include "mmeloc/evaluation/json.hpp"

namespace mmeloc::evaluate {

nlohmann::json latency_json(const LatencyStats& l, std::string_view count_key) {
  nlohmann::json j{{"latency_mean_ms", l.mean_ms},
                   {"latency_p50_ms", l.p50_ms},
                   {"latency_p99_ms", l.p99_ms},
                   {"latency_max_ms", l.max_ms}};
  if (!count_key.empty()) j[std::string(count_key)] = l.count;
  return j;
}

nlohmann::json method_json(const MethodResult& m, const RunResult& run) {
  nlohmann::json j = evaluation::to_json(m.error);
  j["mean_error_axis_m"] = {m.bias_W.x(), m.bias_W.y(), m.bias_W.z()};
  j["outputs"] = m.outputs;
  j["predictions"] = m.predictions;
  j["unaligned"] = m.unaligned;
  j["updates_per_s"] = m.updates_per_s;
  j.update(latency_json(m.latency, "latency_count"));
  j["cpu_cores"] = m.cpu_cores;
  j["rss_mb"] = run.rss_mb;
  if (uses_cct(m.method) && run.cct.available) {
    j["event_recall"] = run.cct.event_recall;
    j["event_precision"] = run.cct.event_precision;
    j["radar_recall"] = run.cct.radar_recall;
    j["radar_precision"] = run.cct.radar_precision;
  }
  return j;
}

nlohmann::json run_json(const RunResult& r) {
  nlohmann::json j;
  j["scenario"] = r.scenario;
  j["scenario_file"] = r.scenario_file;
  j["seconds"] = r.seconds;
  j["start_s"] = r.start_s;
  j["in_view"] = r.in_view;
  j["seed"] = r.seed;
  if (!r.airframe.model.empty()) {
    j["airframe"] = {
        {"model", r.airframe.model},
        {"size_m", {r.airframe.size_m.x(), r.airframe.size_m.y(), r.airframe.size_m.z()}},
        {"rotors", r.airframe.rotors},
        {"rev_per_s", r.airframe.rev_per_s}};
  }
  j["inputs"] = {{"slices", r.slices},
                 {"scans", r.scans},
                 {"events", r.events},
                 {"radar_points", r.radar_points},
                 {"measurements", r.measurements},
                 {"imu_samples", r.imu_samples}};
  if (r.cct.available) {
    j["cct"] = {{"event_recall", r.cct.event_recall},
                {"event_precision", r.cct.event_precision},
                {"radar_recall", r.cct.radar_recall},
                {"radar_precision", r.cct.radar_precision},
                {"event_filter_recall", r.cct.event_filter_recall},
                {"event_filter_precision", r.cct.event_filter_precision},
                {"radar_filter_recall", r.cct.radar_filter_recall},
                {"radar_filter_precision", r.cct.radar_filter_precision},
                {"box_error_median_px", r.cct.box_error_median_px},
                {"tracked_fraction", r.cct.tracked_fraction},
                {"warmup_s", r.cct.warmup_s}};
  } else {
    j["cct"] = nullptr;
    if (!r.cct.unavailable_reason.empty()) j["cct_unavailable"] = r.cct.unavailable_reason;
  }
  if (!r.files.empty()) {
    nlohmann::json files = nlohmann::json::object();
    for (const auto& [role, path] : r.files) files[role] = path;
    j["files"] = std::move(files);
  }
  j["wall_s"] = r.wall_s;
  j["rss_mb"] = r.rss_mb;
  nlohmann::json methods = nlohmann::json::object();
  for (const auto& m : r.methods) methods[m.method] = method_json(m, r);
  j["methods"] = std::move(methods);
  return j;
}

nlohmann::json results_json(const std::vector<RunResult>& runs, const std::string& source) {
  nlohmann::json j;
  j["version"] = kRunJsonVersion;
  j["source"] = source;
  j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) j["runs"].push_back(run_json(r));
  return j;
}

std::string format_table(const RunResult& r) {
  std::string s =
      r.files.empty()
          ? fmt::format("scenario {} ({:.1f} s from {:.2f} s{}, seed {}): ", r.scenario, r.seconds,
                        r.start_s, r.in_view ? ", drone in view" : "", r.seed)
          : fmt::format("files {} ({:.3f} s from {:.6f} s on the pad clock): ", r.scenario,
                        r.seconds, r.start_s);
  s += fmt::format("{} slices, {} scans, {} events, {} radar points, {} CCT measurements\n",
                   r.slices, r.scans, r.events, r.radar_points, r.measurements);
  s += fmt::format(
      "{:<13} {:>7} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>8} {:>9} {:>8} {:>8} {:>6}\n", "method",
      "scored", "mean_m", "med_m", "p90_m", "max_m", "x_m", "y_m", "z_m", "upd/s", "lat50ms",
      "lat99ms", "cores");
  for (const auto& m : r.methods) {
    s += fmt::format(
        "{:<13} {:>7} {:>8.4f} {:>8.4f} {:>8.4f} {:>8.4f} {:>8.4f} {:>8.4f} {:>8.4f} {:>9.1f} "
        "{:>8.3f} {:>8.3f} {:>6.3f}\n",
        m.method, m.scored, m.error.mean, m.error.median, m.error.p90, m.error.max,
        m.error.mean_abs_axis.x(), m.error.mean_abs_axis.y(), m.error.mean_abs_axis.z(),
        m.updates_per_s, m.latency.p50_ms, m.latency.p99_ms, m.cpu_cores);
  }
  if (r.cct.available) {
    s += fmt::format(
        "CCT (after {:.1f} s warm-up): events recall {:.2f} % precision {:.2f} %, radar recall "
        "{:.2f} % precision {:.2f} %\n",
        r.cct.warmup_s, 100 * r.cct.event_recall, 100 * r.cct.event_precision,
        100 * r.cct.radar_recall, 100 * r.cct.radar_precision);
  } else if (!r.cct.unavailable_reason.empty()) {
    s += fmt::format("CCT recall / precision: not available ({})\n", r.cct.unavailable_reason);
  }
  s += fmt::format("wall {:.1f} s, peak RSS {:.0f} MiB (whole process, {} included)\n", r.wall_s,
                   r.rss_mb, r.files.empty() ? "simulators" : "file decoding");
  return s;
}

}  // namespace mmeloc::evaluate
