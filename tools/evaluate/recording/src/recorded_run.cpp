#include "mmeloc/evaluate/recorded_run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "mmeloc/evaluate/recording_reader.hpp"
#include "mmeloc/evaluate/results_json.hpp"
#include "mmeloc/evaluation/json.hpp"

namespace mmeloc::evaluate {
namespace {

double ms(std::int64_t ns) { return static_cast<double>(ns) * 1e-6; }
double mib(std::uint64_t bytes) { return static_cast<double>(bytes) / (1024.0 * 1024.0); }

struct Stage {
  const char* name;
  std::int64_t StageStamps::*from;
  std::int64_t StageStamps::*to;
};
constexpr Stage kStages[] = {
    {"driver", &StageStamps::source_complete_ns, &StageStamps::driver_out_ns},
    {"dds driver->tracker", &StageStamps::driver_out_ns, &StageStamps::tracker_in_ns},
    {"tracker", &StageStamps::tracker_in_ns, &StageStamps::tracker_out_ns},
    {"dds tracker->optimizer", &StageStamps::tracker_out_ns, &StageStamps::optimizer_in_ns},
    {"optimizer", &StageStamps::optimizer_in_ns, &StageStamps::optimizer_out_ns},
};


}  // namespace

bool StageStamps::complete() const {
  const std::int64_t s[] = {source_complete_ns, driver_out_ns,   tracker_in_ns,
                            tracker_out_ns,     optimizer_in_ns, optimizer_out_ns};
  for (std::size_t i = 0; i < std::size(s); ++i) {
    if (s[i] <= 0 || (i > 0 && s[i] < s[i - 1])) return false;
  }
  return true;
}

RecordingResult evaluate_recorded(const RecordedRun& run, const RecordingEvalOptions& o) {
  RecordingResult r;
  r.source = run.source;
  r.pad = run.pad;
  r.outputs = run.locations.size();
  r.topic_messages = run.topic_messages;
  r.missing = run.missing;
  r.undecodable = run.undecodable;

  // Accuracy: every output with a position against the truth at its own stamp.
  evaluation::Trajectory estimate;
  for (const auto& l : run.locations) {
    if (l.has_position) estimate.push_back({l.stamp_ns, l.p_W});
  }
  std::stable_sort(estimate.begin(), estimate.end(),
                   [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  if (!run.truth.empty()) {
    const evaluation::Alignment al = evaluation::align(estimate, run.truth, o.alignment);
    r.scored = al.pairs.size();
    r.unaligned = al.unaligned;
    r.error = evaluation::trajectory_error(al);
    r.truth_span_s = ms(run.truth.back().stamp_ns - run.truth.front().stamp_ns) * 1e-3;
  } else {
    r.unaligned = estimate.size();
  }
  r.updates_per_s = r.truth_span_s > 0 ? static_cast<double>(r.scored) / r.truth_span_s : 0.0;

  // Latency: the stage stamps of every output a measurement triggered (all on one host clock).
  std::vector<double> total;
  std::vector<std::vector<double>> per_stage(std::size(kStages));
  std::int64_t first_out = 0, last_out = 0;
  for (const auto& l : run.locations) {
    const StageStamps& s = l.stages;
    if (s.optimizer_out_ns > 0) {
      first_out = first_out == 0 ? s.optimizer_out_ns : std::min(first_out, s.optimizer_out_ns);
      last_out = std::max(last_out, s.optimizer_out_ns);
    }
    if (!s.complete()) {
      ++r.predictions;
      continue;
    }
    total.push_back(ms(s.optimizer_out_ns - s.source_complete_ns));
    for (std::size_t k = 0; k < std::size(kStages); ++k) {
      per_stage[k].push_back(ms(s.*kStages[k].to - s.*kStages[k].from));
    }
  }
  r.latency = latency_stats(total);
  for (std::size_t k = 0; k < std::size(kStages); ++k) {
    r.stages.push_back({kStages[k].name, latency_stats(per_stage[k])});
  }

  // Resources: each service's reports while the pipeline produced (a report covers the second
  // before it), so start-up waits and the idle tail after the sources finished do not dilute it.
  const std::int64_t from = first_out + static_cast<std::int64_t>(o.health_settle_s * 1e9);
  std::map<std::string, ServiceUsage> usage;
  std::map<std::string, double> cpu_sum;
  for (const auto& h : run.health) {
    ServiceUsage& u = usage[h.instance];
    u.instance = h.instance;
    u.peak_rss_mb = std::max(u.peak_rss_mb, mib(h.peak_rss_bytes));
    if (first_out == 0 || h.stamp_ns < from || h.stamp_ns > last_out) continue;
    ++u.reports;
    cpu_sum[h.instance] += h.cpu_cores;
    u.cpu_cores_max = std::max(u.cpu_cores_max, h.cpu_cores);
    u.rss_mb = std::max(u.rss_mb, mib(h.rss_bytes));
  }
  for (auto& [name, u] : usage) {
    if (u.reports > 0) u.cpu_cores_mean = cpu_sum[name] / static_cast<double>(u.reports);
    r.cpu_cores += u.cpu_cores_mean;
    r.rss_mb += u.rss_mb;
    r.services.push_back(u);
  }
  return r;
}

nlohmann::json recording_json(const RecordingResult& r) {
  nlohmann::json j = evaluation::to_json(r.error);
  j["source"] = r.source;
  j["pad"] = r.pad;
  j["outputs"] = r.outputs;
  j["predictions"] = r.predictions;
  j["scored"] = r.scored;
  j["unaligned"] = r.unaligned;
  j["truth_span_s"] = r.truth_span_s;
  j["updates_per_s"] = r.updates_per_s;
  j.update(latency_json(r.latency, ""));
  j["stages"] = nlohmann::json::object();
  for (const auto& s : r.stages) j["stages"][s.name] = latency_json(s.latency, "count");
  j["cpu_cores"] = r.cpu_cores;
  j["rss_mb"] = r.rss_mb;
  j["services"] = nlohmann::json::object();
  for (const auto& s : r.services) {
    j["services"][s.instance] = {{"reports", s.reports},
                                 {"cpu_cores", s.cpu_cores_mean},
                                 {"cpu_cores_max", s.cpu_cores_max},
                                 {"rss_mb", s.rss_mb},
                                 {"peak_rss_mb", s.peak_rss_mb}};
  }
  j["topics"] = r.topic_messages;
  j["missing"] = r.missing;
  j["undecodable"] = r.undecodable;
  return j;
}

std::string format_recording(const RecordingResult& r) {
  std::string s = fmt::format("evaluation of {} (pad {}), over DDS in real time\n", r.source, r.pad);
  s += fmt::format(
      "  accuracy:  {} locations ({} predictions), {} scored against the recorded ground truth, "
      "{} unaligned\n",
      r.outputs, r.predictions, r.scored, r.unaligned);
  if (r.error.count > 0) {
    s += fmt::format(
        "             3D error mean {:.3f} m, median {:.3f}, p90 {:.3f}, max {:.3f} "
        "(x / y / z mean abs {:.3f} / {:.3f} / {:.3f})\n",
        r.error.mean, r.error.median, r.error.p90, r.error.max, r.error.mean_abs_axis.x(),
        r.error.mean_abs_axis.y(), r.error.mean_abs_axis.z());
  }
  s += fmt::format("  rate:      {:.0f} located updates per second over {:.2f} s of sensor time\n",
                   r.updates_per_s, r.truth_span_s);
  s += fmt::format(
      "  latency:   source -> location p50 {:.3f} ms, p99 {:.3f}, max {:.3f}, mean {:.3f} "
      "({} outputs)\n",
      r.latency.p50_ms, r.latency.p99_ms, r.latency.max_ms, r.latency.mean_ms, r.latency.count);
  for (const auto& st : r.stages) {
    s += fmt::format("             {:<24} p50 {:.3f} ms, p99 {:.3f}, max {:.3f}\n", st.name,
                     st.latency.p50_ms, st.latency.p99_ms, st.latency.max_ms);
  }
  s += fmt::format("  resources: {:.3f} cores, {:.1f} MiB resident in total\n", r.cpu_cores,
                   r.rss_mb);
  for (const auto& u : r.services) {
    s += fmt::format("             {:<24} {:.3f} cores (max {:.3f}), {:.1f} MiB (peak {:.1f}), "
                     "{} reports\n",
                     u.instance, u.cpu_cores_mean, u.cpu_cores_max, u.rss_mb, u.peak_rss_mb,
                     u.reports);
  }
  if (r.missing > 0 || r.undecodable > 0) {
    s += fmt::format("  recording: {} samples missing, {} undecodable\n", r.missing,
                     r.undecodable);
  }
  // The goals for the real-time run (paper: 5.12 ms mean, >150 Hz, 18 % CPU, 115 MB).
  auto goal = [&](const char* what, double value, double bound, bool at_most, const char* unit) {
    const bool met = at_most ? value <= bound : value >= bound;
    s += fmt::format("             {:<34} {:>9.3f} {:<6} goal {} {:g}: {}\n", what, value, unit,
                     at_most ? "<=" : ">=", bound,
                     met ? std::string("met")
                         : fmt::format("missed by {:.0f} %",
                                       100.0 * std::abs(value - bound) / bound));
  };
  s += "  goals:\n";
  goal("end-to-end latency p50", r.latency.p50_ms, 1.0, true, "ms");
  goal("end-to-end latency p99", r.latency.p99_ms, 2.0, true, "ms");
  goal("located updates per second", r.updates_per_s, 1000.0, false, "Hz");
  goal("CPU, all services", r.cpu_cores, 0.5, true, "cores");
  goal("resident memory, all services", r.rss_mb, 120.0, true, "MiB");
  return s;
}

int run_recording_command(const RecordingCommand& c) {
  RecordingResult r;
  try {
    r = evaluate_recorded(read_recorded_run(c.recording, c.pad));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mmeloc-evaluate recording: %s\n", e.what());
    return 1;
  }
  std::fputs(format_recording(r).c_str(), stdout);
  if (!c.json_file.empty()) {
    nlohmann::json doc = {{"version", kRunJsonVersion}, {"source", "recording"},
                          {"recording", recording_json(r)}};
    std::ofstream out(c.json_file);
    out << doc.dump(2) << "\n";
    if (!out) {
      std::fprintf(stderr, "mmeloc-evaluate recording: cannot write %s\n", c.json_file.c_str());
      return 1;
    }
    std::printf("wrote %s\n", c.json_file.c_str());
  }
  return 0;
}

}  // namespace mmeloc::evaluate
