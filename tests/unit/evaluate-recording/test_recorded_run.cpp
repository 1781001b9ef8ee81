// evaluate_recorded on a hand-made run: the truth is a straight line, the outputs sit at known
// offsets from it, the stage stamps and the health reports are chosen so that every figure can be
// computed by hand.
#include <gtest/gtest.h>

#include "mmeloc/evaluate/recorded_run.hpp"

namespace mmeloc::evaluate {
namespace {

constexpr std::int64_t kMs = 1'000'000;

Eigen::Vector3d truth_at(double t_s) { return {t_s, 0.0, 2.0}; }

RecordedLocation location(double t_s, const Eigen::Vector3d& offset, bool has_position = true) {
  RecordedLocation l;
  l.stamp_ns = static_cast<std::int64_t>(t_s * 1e9);
  l.p_W = truth_at(t_s) + offset;
  l.has_position = has_position;
  return l;
}

// Stage stamps from `t0` with the given stage durations [ms].
StageStamps stages(std::int64_t t0, double driver, double dds1, double tracker, double dds2,
                   double optimizer) {
  StageStamps s;
  s.source_complete_ns = t0;
  s.driver_out_ns = s.source_complete_ns + static_cast<std::int64_t>(driver * kMs);
  s.tracker_in_ns = s.driver_out_ns + static_cast<std::int64_t>(dds1 * kMs);
  s.tracker_out_ns = s.tracker_in_ns + static_cast<std::int64_t>(tracker * kMs);
  s.optimizer_in_ns = s.tracker_out_ns + static_cast<std::int64_t>(dds2 * kMs);
  s.optimizer_out_ns = s.optimizer_in_ns + static_cast<std::int64_t>(optimizer * kMs);
  return s;
}

RecordedRun hand_made_run() {
  RecordedRun run;
  run.pad = "A";
  for (int i = 0; i < 100; ++i) {  // 100 Hz over 0 .. 0.99 s
    const double t = 0.01 * i;
    run.truth.push_back({static_cast<std::int64_t>(std::llround(t * 1e9)), truth_at(t)});
  }
  // Errors 0.03, 0.04, 0.05 m; one without a position; one after the truth's end.
  RecordedLocation a = location(0.105, {0.03, 0.0, 0.0});
  a.stages = stages(10'000 * kMs, 0.1, 0.2, 0.4, 0.1, 0.2);  // 1.0 ms end to end
  RecordedLocation b = location(0.5, {0.0, 0.04, 0.0});
  b.stages = stages(12'000 * kMs, 0.5, 0.5, 1.0, 0.5, 0.5);  // 3.0 ms
  RecordedLocation c = location(0.9, {0.0, 0.0, -0.05});
  c.stages.optimizer_out_ns = 14'000 * kMs;  // a prediction: only the optimizer's stamp
  RecordedLocation d = location(0.2, {5.0, 5.0, 5.0}, /*has_position=*/false);
  d.stages = stages(11'000 * kMs, 0.1, 0.1, 0.1, 0.1, 0.1);  // 0.5 ms, counted in latency
  RecordedLocation e = location(1.5, {0.0, 0.0, 0.0});
  e.stages.optimizer_out_ns = 13'000 * kMs;
  run.locations = {a, d, b, c, e};

  // Outputs from 10.001 s to 14 s of host time: reports count from 11.001 s to 14 s.
  auto report = [&](const char* who, double t_s, double cpu, double rss_mib, double peak_mib) {
    run.health.push_back({who, static_cast<std::int64_t>(t_s * 1e9), cpu,
                          static_cast<std::uint64_t>(rss_mib * 1024 * 1024),
                          static_cast<std::uint64_t>(peak_mib * 1024 * 1024)});
  };
  report("A/tracker", 9.0, 0.9, 200.0, 210.0);  // start-up: outside the window
  report("A/tracker", 11.5, 0.2, 50.0, 210.0);
  report("A/tracker", 12.5, 0.3, 60.0, 210.0);
  report("A/tracker", 13.5, 0.4, 55.0, 210.0);
  report("A/tracker", 15.0, 0.05, 40.0, 210.0);  // idle tail: outside
  report("A/optimizer", 12.0, 0.1, 30.0, 31.0);
  return run;
}

TEST(EvaluateRecorded, GivenHandMadeRunThenErrorsAreThoseOfTheKnownOffsets) {
  const RecordingResult r = evaluate_recorded(hand_made_run());
  EXPECT_EQ(r.outputs, 5u);
  EXPECT_EQ(r.scored, 3u);
  EXPECT_EQ(r.unaligned, 1u);
  EXPECT_NEAR(r.error.mean, 0.04, 1e-9);
  EXPECT_NEAR(r.error.median, 0.04, 1e-9);
  EXPECT_NEAR(r.error.max, 0.05, 1e-9);
  EXPECT_NEAR(r.error.mean_abs_axis.x(), 0.01, 1e-9);
  EXPECT_NEAR(r.truth_span_s, 0.99, 1e-9);
  EXPECT_NEAR(r.updates_per_s, 3.0 / 0.99, 1e-9);
}

TEST(EvaluateRecorded, GivenStageStampsThenLatencyIsSourceToOptimizerOutPerStage) {
  const RecordingResult r = evaluate_recorded(hand_made_run());
  EXPECT_EQ(r.predictions, 2u);  // c and e have no triggering measurement's stamps
  ASSERT_EQ(r.latency.count, 3u);  // 1.0, 0.5 and 3.0 ms
  EXPECT_NEAR(r.latency.p50_ms, 1.0, 1e-9);
  EXPECT_NEAR(r.latency.max_ms, 3.0, 1e-9);
  EXPECT_NEAR(r.latency.mean_ms, 1.5, 1e-9);
  ASSERT_EQ(r.stages.size(), 5u);
  EXPECT_EQ(r.stages[2].name, "tracker");
  EXPECT_NEAR(r.stages[2].latency.max_ms, 1.0, 1e-9);
  EXPECT_NEAR(r.stages[2].latency.p50_ms, 0.4, 1e-9);  // 0.1, 0.4, 1.0
  EXPECT_EQ(r.stages[1].name, "dds driver->tracker");
  EXPECT_NEAR(r.stages[1].latency.mean_ms, (0.2 + 0.1 + 0.5) / 3.0, 1e-9);
}

TEST(EvaluateRecorded, GivenHealthReportsThenOnlyThoseWhileProducingCount) {
  const RecordingResult r = evaluate_recorded(hand_made_run());
  ASSERT_EQ(r.services.size(), 2u);
  const ServiceUsage& opt = r.services[0];  // by instance name: "A/optimizer" < "A/tracker"
  const ServiceUsage& trk = r.services[1];
  EXPECT_EQ(trk.instance, "A/tracker");
  EXPECT_EQ(trk.reports, 3u);
  EXPECT_NEAR(trk.cpu_cores_mean, 0.3, 1e-6);
  EXPECT_NEAR(trk.cpu_cores_max, 0.4, 1e-6);
  EXPECT_NEAR(trk.rss_mb, 60.0, 1e-9);
  EXPECT_NEAR(trk.peak_rss_mb, 210.0, 1e-9);
  EXPECT_EQ(opt.reports, 1u);
  EXPECT_NEAR(r.cpu_cores, 0.4, 1e-6);
  EXPECT_NEAR(r.rss_mb, 90.0, 1e-9);
}

TEST(EvaluateRecorded, GivenStampsOutOfOrderThenTheOutputIsNotStageTimed) {
  StageStamps s = stages(kMs, 0.1, 0.1, 0.1, 0.1, 0.1);
  EXPECT_TRUE(s.complete());
  s.tracker_out_ns = s.tracker_in_ns - 1;  // a clock from another host
  EXPECT_FALSE(s.complete());
}

TEST(EvaluateRecorded, GivenResultThenJsonHasTheDocumentedFields) {
  const nlohmann::json j = recording_json(evaluate_recorded(hand_made_run()));
  for (const char* k : {"mean_error_m", "median_error_m", "p90_error_m", "max_error_m",
                        "updates_per_s", "latency_p50_ms", "latency_p99_ms", "cpu_cores",
                        "rss_mb", "stages", "services"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_NEAR(j["mean_error_m"].get<double>(), 0.04, 1e-9);
  EXPECT_NEAR(j["services"]["A/tracker"]["cpu_cores"].get<double>(), 0.3, 1e-6);
  EXPECT_EQ(j["stages"]["optimizer"]["count"].get<int>(), 3);
}

}  // namespace
}  // namespace mmeloc::evaluate
