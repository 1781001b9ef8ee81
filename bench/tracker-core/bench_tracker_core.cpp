// CCT on one core, on a generated ~3 M ev/s EVK4 stream: a quadcopter at 4.5 m (four 2-blade
// rotors at 120 rev/s, ~2.3 M ev/s) plus uniform background noise (25 % of the events, the
// paper's Fig. 2b share), with 200 Hz radar scans of the drone, a multipath ghost and clutter.
//  - BM_SaeFilter: the SAE similarity-informed filter alone [events/s].
//  - BM_EventPath: filter + grid detection + micro-motion histogram, per 1 ms slice [events/s];
//    target >= 20 M ev/s.
//  - BM_CctSlice: the whole tracker per 1 ms slice (events, tracks, alignment, micro-motion,
//    structure, landing choice, outputs); counters p50_us / p90_us / p99_us / max_us of the wall
//    time per slice after the first 100 ms, and cpu_p50_us / cpu_p99_us of the thread's CPU time
//    (the same without preemption by other processes); target p99 <= 0.5 ms per 1 ms slice.
//  - BM_EventPathSim / BM_CctSliceSim: the same on 1 s of the simulated indoor default (the
//    drivers' simulators through tracker_eval::simulate_inputs), scans in arrival order.
#include <benchmark/benchmark.h>

#include <ctime>
#include <mmeloc/geometry/calibration.hpp>
#include <random>
#include <span>
#include <vector>

#include "mmeloc/stats/stats.hpp"
#include "mmeloc/tracker/cct.hpp"
#include "mmeloc/tracker/grid_detector.hpp"
#include "mmeloc/tracker/micro_motion.hpp"
#include "mmeloc/tracker/sae_filter.hpp"
#include "mmeloc/tracker_eval/evaluation.hpp"
#include "synthetic.hpp"

namespace tr = mmeloc::tracker;
namespace test = mmeloc::tracker::test;

namespace {

constexpr int kW = 1280, kH = 720;
constexpr int kSlices = 1000;                 // one second of 1 ms slices
constexpr std::int64_t kStartUs = 1'000'000;  // [us] pad time of the stream's start
constexpr std::size_t kPrefetch = 8;          // events ahead, as Cct::feed_events

// [ns] CPU time of this thread: a slice's cost without the time other processes had the core.
std::int64_t thread_cpu_ns() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

const mmeloc::geometry::Calibration& calibration() {
  static const auto c =
      mmeloc::geometry::load_calibration(MMELOC_SOURCE_DIR "/config/calibration/pad_default.yaml");
  return c;
}

const tr::Params& params() {
  static const tr::Params p = tr::load_params(MMELOC_SOURCE_DIR "/config/tracker/tracker.yaml");
  return p;
}

// The drone's centre in E [m]: drifting 0.3 m/s across the image at 4.5 m.
Eigen::Vector3d drone_at(double t_s) { return {-0.2 + 0.3 * t_s, 0.1, 4.5}; }

struct Stream {
  std::vector<test::Event> events;     // time-sorted
  std::vector<std::size_t> slice_end;  // events[slice_end[i-1] .. slice_end[i]) is slice i
  std::size_t drone_events = 0;
};

const Stream& stream() {
  static const Stream s = [] {
    Stream out;
    std::mt19937_64 rng(7);
    const auto& cam = calibration().camera;
    std::vector<test::Event> slice;
    for (int i = 0; i < kSlices; ++i) {
      const std::int64_t t0 = kStartUs + i * 1000, t1 = t0 + 1000;
      const double t_mid = 1e-3 * (i + 0.5);
      const Eigen::Vector3d p = drone_at(t_mid);
      const double f = cam.fx / p.z();
      const auto sprite =
          test::DroneSprite::quad(cam.fx * p.x() / p.z() + cam.cx, cam.fy * p.y() / p.z() + cam.cy,
                                  0.08 * f, 0.0725 * f, 0.06 * f, 120.0);
      slice.clear();
      sprite.emit(t0, t1, kW, kH, slice);
      out.drone_events += slice.size();
      // Noise: a quarter of all events.
      test::emit_noise(static_cast<double>(slice.size()) / 3.0 * 1000.0, t0, t1, kW, kH, rng,
                       slice);
      test::sort_by_time(slice);
      out.events.insert(out.events.end(), slice.begin(), slice.end());
      out.slice_end.push_back(out.events.size());
    }
    return out;
  }();
  return s;
}

// Radar scans at 200 Hz (stamps offset from the slices by 0.3 ms): the drone's three points, a
// ghost 1.2 m behind it and a static reflector.
std::vector<mmeloc::radar_driver::RadarPoint> scan_at(double t_s) {
  const Eigen::Vector3d c = drone_at(t_s);
  const auto& T_ER = calibration().T_ER;
  return {test::radar_point_at(c + Eigen::Vector3d(0.03, 0, 0), T_ER),
          test::radar_point_at(c - Eigen::Vector3d(0.03, 0, 0), T_ER),
          test::radar_point_at(c + Eigen::Vector3d(0, 0.03, 0.02), T_ER),
          test::radar_point_at(c + 1.2 * c.normalized(), T_ER),
          test::radar_point_at({-2.0, 1.5, 4.5}, T_ER)};
}

void BM_SaeFilter(benchmark::State& state) {
  const Stream& s = stream();
  tr::SaeFilter sae(params().sae, kW, kH);
  std::int64_t offset = 0;  // each pass continues the clock
  std::size_t kept = 0;
  for (auto _ : state) {
    for (std::size_t k = 0; k < s.events.size(); ++k) {
      const test::Event& e = s.events[k];
      if (k + kPrefetch < s.events.size()) {
        sae.prefetch(s.events[k + kPrefetch].x, s.events[k + kPrefetch].y);
      }
      kept += sae.process(e.t_us + offset, e.x, e.y, e.p) == tr::EventFilterResult::kKept;
    }
    offset += kSlices * 1000;
  }
  benchmark::DoNotOptimize(kept);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.events.size()));
  state.counters["kept_share"] =
      static_cast<double>(kept) / static_cast<double>(state.iterations() * s.events.size());
}
BENCHMARK(BM_SaeFilter)->Unit(benchmark::kMillisecond);

void BM_EventPath(benchmark::State& state) {
  const Stream& s = stream();
  tr::SaeFilter sae(params().sae, kW, kH);
  tr::GridDetector grid(params().grid, kW, kH);
  tr::MicroMotionHistogram hist(params().micro_motion, kW, kH);
  std::int64_t offset = 0;
  std::size_t proposals = 0;
  for (auto _ : state) {
    std::size_t begin = 0;
    for (int i = 0; i < kSlices; ++i) {
      const std::size_t end = s.slice_end[static_cast<std::size_t>(i)];
      for (std::size_t k = begin; k < end; ++k) {
        const test::Event& e = s.events[k];
        if (k + kPrefetch < end) sae.prefetch(s.events[k + kPrefetch].x, s.events[k + kPrefetch].y);
        const std::int64_t t = e.t_us + offset;
        if (sae.process(t, e.x, e.y, e.p) == tr::EventFilterResult::kKept) {
          grid.add(t, e.x, e.y, e.p);
          hist.add(t, e.x, e.y, e.p);
        }
      }
      begin = end;
      const std::int64_t now = kStartUs + (i + 1) * 1000 + offset;
      proposals += grid.detect(now).size();
      hist.advance(now);
    }
    offset += kSlices * 1000;
  }
  benchmark::DoNotOptimize(proposals);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.events.size()));
  state.counters["stream_Mev_s"] = static_cast<double>(s.events.size()) / 1e6;
  state.counters["proposals_per_slice"] =
      static_cast<double>(proposals) / static_cast<double>(state.iterations() * kSlices);
}
BENCHMARK(BM_EventPath)->Unit(benchmark::kMillisecond);

void BM_CctSlice(benchmark::State& state) {
  const Stream& s = stream();
  mmeloc::stats::LatencyHistogram latency;
  mmeloc::stats::LatencyHistogram cpu;
  std::size_t measurements = 0;
  // One tracker for the whole run, as in the node; each pass replays the stream one stream
  // length later (events shifted while the clock is stopped).
  tr::Cct cct(params(), calibration());
  std::vector<test::Event> slice;
  std::int64_t offset_us = 0;
  int slice_count = 0;
  for (auto _ : state) {
    double next_scan_s = 0.0003;
    std::size_t begin = 0;
    for (int i = 0; i < kSlices; ++i) {
      const std::size_t end = s.slice_end[static_cast<std::size_t>(i)];
      state.PauseTiming();
      slice.assign(s.events.begin() + static_cast<std::ptrdiff_t>(begin),
                   s.events.begin() + static_cast<std::ptrdiff_t>(end));
      for (test::Event& e : slice) e.t_us += offset_us;
      state.ResumeTiming();
      const std::int64_t end_ns = (kStartUs + offset_us + (i + 1) * 1000) * 1000;
      const std::int64_t c0 = thread_cpu_ns();
      const std::int64_t t0 = mmeloc::stats::monotonic_ns();
      while (next_scan_s * 1e3 <= i + 1) {
        const auto pts = scan_at(next_scan_s);
        cct.feed_radar((kStartUs + offset_us) * 1000 + static_cast<std::int64_t>(next_scan_s * 1e9),
                       pts);
        next_scan_s += 0.005;
      }
      const auto m = cct.feed_events(slice, end_ns);
      const std::int64_t t1 = mmeloc::stats::monotonic_ns();
      const std::int64_t c1 = thread_cpu_ns();
      if (slice_count++ >= 100) {
        latency.record(static_cast<std::uint64_t>(t1 - t0));
        cpu.record(static_cast<std::uint64_t>(c1 - c0));
      }
      measurements += m.has_value();
      begin = end;
    }
    offset_us += kSlices * 1000;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.events.size()));
  state.counters["p50_us"] = 1e-3 * static_cast<double>(latency.percentile(0.50));
  state.counters["p90_us"] = 1e-3 * static_cast<double>(latency.percentile(0.90));
  state.counters["p99_us"] = 1e-3 * static_cast<double>(latency.percentile(0.99));
  state.counters["max_us"] = 1e-3 * static_cast<double>(latency.max());
  state.counters["cpu_p50_us"] = 1e-3 * static_cast<double>(cpu.percentile(0.50));
  state.counters["cpu_p99_us"] = 1e-3 * static_cast<double>(cpu.percentile(0.99));
  state.counters["measured_share"] =
      static_cast<double>(measurements) / static_cast<double>(state.iterations() * kSlices);
  state.counters["stream_Mev_s"] = static_cast<double>(s.events.size()) / 1e6;
}
BENCHMARK(BM_CctSlice)->Unit(benchmark::kMillisecond);

// The simulated indoor default (the event-driver's and radar-driver's own simulators, 1 s from
// the first window in which the drone stays 100 px inside the image: ~3.4 M ev/s with the
// drone, the mesh and 22 % background; ~30 radar points per scan), in arrival order.
struct SimStream {
  std::vector<test::Event> events;
  std::vector<std::size_t> slice_end;
  std::vector<std::int64_t> slice_end_ns;
  struct Scan {
    std::int64_t stamp_ns;
    std::vector<mmeloc::radar_driver::RadarPoint> points;
    std::size_t before_slice;  // delivered before this slice
  };
  std::vector<Scan> scans;
  std::int64_t span_us = 0;
};

const SimStream& sim_stream() {
  static const SimStream s = [] {
    SimStream out;
    mmeloc::tracker_eval::EvalOptions o;
    o.root_dir = MMELOC_SOURCE_DIR;
    o.scenario_file = "config/scenarios/indoor_default.yaml";
    o.seconds = 1.0;
    o.start_s = mmeloc::tracker_eval::find_in_view_window(o, o.seconds, 100.0, 0.0, 20.0);
    mmeloc::tracker_eval::simulate_inputs(
        o,
        [&](std::int64_t, std::int64_t end_us, std::span<const test::Event> ev) {
          out.events.insert(out.events.end(), ev.begin(), ev.end());
          out.slice_end.push_back(out.events.size());
          out.slice_end_ns.push_back(end_us * 1000);
        },
        [&](std::int64_t stamp, std::span<const mmeloc::radar_driver::RadarPoint> pts) {
          out.scans.push_back({stamp, {pts.begin(), pts.end()}, out.slice_end.size()});
        });
    out.span_us = std::llround(o.seconds * 1e6);
    return out;
  }();
  return s;
}

void BM_EventPathSim(benchmark::State& state) {
  const SimStream& s = sim_stream();
  tr::SaeFilter sae(params().sae, kW, kH);
  tr::GridDetector grid(params().grid, kW, kH);
  tr::MicroMotionHistogram hist(params().micro_motion, kW, kH);
  std::int64_t offset = 0;
  std::size_t proposals = 0;
  for (auto _ : state) {
    std::size_t begin = 0;
    for (std::size_t i = 0; i < s.slice_end.size(); ++i) {
      const std::size_t end = s.slice_end[i];
      for (std::size_t k = begin; k < end; ++k) {
        const test::Event& e = s.events[k];
        if (k + kPrefetch < end) sae.prefetch(s.events[k + kPrefetch].x, s.events[k + kPrefetch].y);
        const std::int64_t t = e.t_us + offset;
        if (sae.process(t, e.x, e.y, e.p) == tr::EventFilterResult::kKept) {
          grid.add(t, e.x, e.y, e.p);
          hist.add(t, e.x, e.y, e.p);
        }
      }
      begin = end;
      const std::int64_t now = s.slice_end_ns[i] / 1000 + offset;
      proposals += grid.detect(now).size();
      hist.advance(now);
    }
    offset += s.span_us;
  }
  benchmark::DoNotOptimize(proposals);
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.events.size()));
  state.counters["stream_Mev_s"] = static_cast<double>(s.events.size()) / 1e6;
}
BENCHMARK(BM_EventPathSim)->Unit(benchmark::kMillisecond);

void BM_CctSliceSim(benchmark::State& state) {
  const SimStream& s = sim_stream();
  mmeloc::stats::LatencyHistogram latency;
  mmeloc::stats::LatencyHistogram cpu;
  std::size_t measurements = 0;
  tr::Cct cct(params(), calibration());
  std::vector<test::Event> slice;
  std::int64_t offset_us = 0;
  int slice_count = 0;
  for (auto _ : state) {
    std::size_t begin = 0, next_scan = 0;
    for (std::size_t i = 0; i < s.slice_end.size(); ++i) {
      const std::size_t end = s.slice_end[i];
      state.PauseTiming();
      slice.assign(s.events.begin() + static_cast<std::ptrdiff_t>(begin),
                   s.events.begin() + static_cast<std::ptrdiff_t>(end));
      for (test::Event& e : slice) e.t_us += offset_us;
      state.ResumeTiming();
      const std::int64_t c0 = thread_cpu_ns();
      const std::int64_t t0 = mmeloc::stats::monotonic_ns();
      while (next_scan < s.scans.size() && s.scans[next_scan].before_slice <= i) {
        cct.feed_radar(s.scans[next_scan].stamp_ns + offset_us * 1000, s.scans[next_scan].points);
        ++next_scan;
      }
      const auto m = cct.feed_events(slice, s.slice_end_ns[i] + offset_us * 1000);
      const std::int64_t t1 = mmeloc::stats::monotonic_ns();
      const std::int64_t c1 = thread_cpu_ns();
      if (slice_count++ >= 100) {
        latency.record(static_cast<std::uint64_t>(t1 - t0));
        cpu.record(static_cast<std::uint64_t>(c1 - c0));
      }
      measurements += m.has_value();
      begin = end;
    }
    offset_us += s.span_us;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations()) *
                          static_cast<std::int64_t>(s.events.size()));
  state.counters["p50_us"] = 1e-3 * static_cast<double>(latency.percentile(0.50));
  state.counters["p90_us"] = 1e-3 * static_cast<double>(latency.percentile(0.90));
  state.counters["p99_us"] = 1e-3 * static_cast<double>(latency.percentile(0.99));
  state.counters["max_us"] = 1e-3 * static_cast<double>(latency.max());
  state.counters["cpu_p50_us"] = 1e-3 * static_cast<double>(cpu.percentile(0.50));
  state.counters["cpu_p99_us"] = 1e-3 * static_cast<double>(cpu.percentile(0.99));
  state.counters["measured_share"] = static_cast<double>(measurements) /
                                     static_cast<double>(state.iterations() * s.slice_end.size());
  state.counters["stream_Mev_s"] = static_cast<double>(s.events.size()) / 1e6;
  state.counters["radar_pts_per_scan"] =
      s.scans.empty() ? 0.0
                      : [&] {
                          std::size_t n = 0;
                          for (const auto& sc : s.scans) n += sc.points.size();
                          return static_cast<double>(n) / static_cast<double>(s.scans.size());
                        }();
}
BENCHMARK(BM_CctSliceSim)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
