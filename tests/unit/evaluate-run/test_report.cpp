// GIVEN hand-made run results WHEN written up THEN the report states its source, puts the paper's
// numbers beside ours and checks the goals; the plots are small PNG files.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "mmeloc/evaluate/report.hpp"
#ifdef MMELOC_EVALUATE_PLOTS
#include "mmeloc/evaluate/plots.hpp"
#endif

namespace ev = mmeloc::evaluate;
namespace fs = std::filesystem;

namespace {
// A run of `scenario` in which `method` is off by `offset_m` along x at every output.
ev::RunResult hand_made(const std::string& scenario,
                        const std::vector<std::pair<std::string, double>>& methods) {
  ev::RunResult r;
  r.scenario = scenario;
  r.seconds = 1.0;
  for (int i = 0; i <= 1000; ++i) {
    const std::int64_t t = i * 1'000'000LL;
    r.truth.push_back({t, Eigen::Vector3d(0.001 * i, 0.0, 3.0 + 0.0005 * i)});
  }
  for (const auto& [name, offset] : methods) {
    ev::MethodResult m;
    m.method = name;
    for (int i = 0; i < 1000; ++i) {
      const auto& t = r.truth[static_cast<std::size_t>(i)];
      // The truth moves 1 mm along x and 0.5 mm along z per ms: 1.118 m/s.
      m.track.push_back({t.stamp_ns, t.p + Eigen::Vector3d(offset, 0, 0), t.p, t.p.norm(), 1.118});
      m.latencies_ms.push_back(0.1 + 0.001 * i);
    }
    m.scored = m.outputs = 1000;
    m.bias_W = Eigen::Vector3d(offset, 0, 0);
    m.error.mean_abs_axis = Eigen::Vector3d(offset, 0, 0);
    m.error.count = 1000;
    m.error.mean = m.error.median = m.error.p90 = m.error.max = offset;
    m.updates_per_s = 1000.0;
    m.latency = ev::latency_stats(m.latencies_ms);
    r.methods.push_back(std::move(m));
  }
  return r;
}
}  // namespace

TEST(EvaluateRunReport, GivenRunsThenSourcePaperNumbersAndGoalsAreStated) {
  const std::vector<ev::RunResult> runs{
      hand_made("indoor_default", {{"mmeloc", 0.04},
                                   {"radar-only", 0.2},
                                   {"event-mono", 0.3},
                                   {"event-stereo", 0.1},
                                   {"gajo-no-cct", 0.08}}),
      hand_made("occlusion_50", {{"mmeloc", 0.09}, {"radar-only", 0.05}})};
  ev::ReportSettings st;
  st.command = "mmeloc-evaluate suite --seconds 1";
  st.seconds = 1.0;
  const std::string md = ev::results_markdown(runs, st);
  EXPECT_NE(md.find("comes from the project's simulator"), std::string::npos);
  EXPECT_NE(md.find("What a real pad would change"), std::string::npos);
  EXPECT_NE(md.find("mmeloc-evaluate suite --seconds 1"), std::string::npos);
  // Fig. 13 row: ours beside the paper's 0.083 m.
  EXPECT_NE(md.find("| mmE-Loc (`mmeloc`) | 0.040 | 0.040 | 0.040 | 0.040 |"), std::string::npos)
      << md;
  EXPECT_NE(md.find("0.083"), std::string::npos);
  // Fig. 22: 0.04 against 0.2 and 0.3 is 80 % and 86.7 % lower.
  EXPECT_NE(md.find("+80.0 %"), std::string::npos);
  EXPECT_NE(md.find("+86.7 %"), std::string::npos);
  // ... and 0.1 (two event cameras) is 60 % higher, the paper's (0.209 - 0.083) / 0.209 = 60.3 %.
  EXPECT_NE(md.find("| vs two event cameras (`event-stereo`) | +60.0 % | 60.3 % |"),
            std::string::npos)
      << md;
  // Fig. 16's first row: every baseline beside its paper value, EventDodge-D's 0.209 included.
  EXPECT_NE(md.find("| DJI Mini 3 Pro | `indoor_default` | 0.040 | 0.083 | 0.200 | 0.261 | 0.300 | "
                    "0.345 | 0.100 | 0.209 |"),
            std::string::npos)
      << md;
  // Fig. 23: GAJO without CCT beside the paper's 0.139 m.
  EXPECT_NE(md.find("| + event camera with GAJO (no CCT) | `gajo-no-cct` | 0.080 |"),
            std::string::npos)
      << md;
  // Goals: indoor 0.04 <= 0.05 met; occlusion_50 at 0.09 > 0.08 not met, and behind radar-only.
  EXPECT_NE(md.find("Indoor default mean error at most 0.05 m: **met** (0.040)"), std::string::npos);
  EXPECT_NE(md.find("**not met** (worst `occlusion_50`, 0.090 m)"), std::string::npos) << md;
  EXPECT_NE(md.find("radar-only on `occlusion_50`"), std::string::npos);
  // Every mmE-Loc output is 0.04 m off along +x: a pure bias, equal to the mean absolute error.
  EXPECT_NE(md.find("(bias, x / y / z) is +0.040 / +0.000 / +0.000 m against a mean absolute "
                    "error of +0.040 / +0.000 / +0.000 m"),
            std::string::npos)
      << md;
}

#ifdef MMELOC_EVALUATE_PLOTS
TEST(EvaluateRunReport, GivenARunThenEveryPlotIsASmallPng) {
  const ev::RunResult r = hand_made("indoor_default", {{"mmeloc", 0.04}, {"ekf", 0.06}});
  const fs::path dir = fs::path(MMELOC_BINARY_DIR) / "testing" / "evaluate-run" / "plots";
  fs::create_directories(dir);
  const std::vector<fs::path> files{dir / "cdf.png", dir / "trajectory.png", dir / "dist.png",
                                    dir / "latency.png", dir / "speed.png"};
  ev::plot_error_cdf(r, files[0].string());
  ev::plot_trajectory(r, "mmeloc", files[1].string());
  ev::plot_error_vs_distance({r}, files[2].string());
  ev::plot_latency_cdf(r, files[3].string());
  ev::plot_error_vs_speed({r}, files[4].string());
  for (const auto& f : files) {
    std::ifstream in(f, std::ios::binary);
    char sig[8] = {};
    in.read(sig, 8);
    EXPECT_EQ(std::string(sig + 1, 3), "PNG") << f;
    EXPECT_GT(fs::file_size(f), 1000u) << f;
    EXPECT_LT(fs::file_size(f), 100'000u) << f;
  }
  EXPECT_THROW(ev::plot_trajectory(r, "radar-only", (dir / "x.png").string()),
               std::invalid_argument);
}
#endif
