// Simulated radar throughput on one core: synthesis of one frame's IF samples from the scenario
// world, and synthesis + the host FMCW chain + labelling (the radar driver's `source: sim` per
// frame). Target: synthesis + chain below 5 ms, i.e. real time at 200 Hz frames. Read the CPU
// column: the machine may be shared.
#include <benchmark/benchmark.h>

#include <string>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/driver_config.hpp"
#include "mmeloc/radar_driver/sim_radar.hpp"
#include "mmeloc/radar_driver/sim_source.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

using namespace mmeloc::radar_driver;

namespace {

const std::string kSource = MMELOC_SOURCE_DIR;

struct Setup {
  ChirpConfig chirp = load_chirp_config(kSource + "/config/radar/iwr1843_200hz.cfg");
  mmeloc::geometry::Calibration calib =
      mmeloc::geometry::load_calibration(kSource + "/config/calibration/pad_default.yaml");
  ProcessingParams processing =
      load_processing_params(kSource + "/config/radar/processing_default.yaml");
  SimParams sim =
      load_radar_driver_config(kSource + "/config/radar-driver/radar_driver.yaml").sim.params;
};

const Setup& setup() {
  static const Setup s;
  return s;
}

mmeloc::scenario::World world(const std::string& name) {
  return mmeloc::scenario::World(
      mmeloc::scenario::load_scenario(kSource + "/config/scenarios/" + name + ".yaml"), 1);
}

// Frames are taken 5 ms apart from t = 5 s on, wrapping after 10 s of scenario time.
std::int64_t frame_ns(std::int64_t k) { return 5'000'000'000LL + (k % 2000) * 5'000'000LL; }

void synthesis(benchmark::State& state, const std::string& scenario) {
  const auto w = world(scenario);
  RadarSimulator sim(w, setup().calib, setup().chirp, setup().sim, 1);
  RadarCube cube;
  std::vector<ScattererTruth> truth;
  std::int64_t k = 0;
  double moving = 0.0;
  for (auto _ : state) {
    sim.synthesize(frame_ns(k++), cube, truth);
    benchmark::DoNotOptimize(cube.samples.data());
    moving += sim.last_stats().dynamic_scatterers;
  }
  state.counters["moving_scatterers"] = moving / static_cast<double>(state.iterations());
  state.counters["static_scatterers"] = sim.last_stats().static_scatterers;
  state.SetItemsProcessed(state.iterations());
}

void BM_SynthesisIndoorDefault(benchmark::State& state) { synthesis(state, "indoor_default"); }
BENCHMARK(BM_SynthesisIndoorDefault)->Unit(benchmark::kMillisecond);
void BM_SynthesisMultiDrone(benchmark::State& state) { synthesis(state, "multi_drone"); }
BENCHMARK(BM_SynthesisMultiDrone)->Unit(benchmark::kMillisecond);
void BM_SynthesisOutdoorDefault(benchmark::State& state) { synthesis(state, "outdoor_default"); }
BENCHMARK(BM_SynthesisOutdoorDefault)->Unit(benchmark::kMillisecond);

// Synthesis + FmcwProcessor + labels: one frame of the radar driver's simulated source.
void simulated_source(benchmark::State& state, const std::string& scenario) {
  const auto w = world(scenario);
  SimulatedRadarSource source(w, setup().calib, setup().chirp, setup().processing, setup().sim, 1,
                              5'000'000'000LL);
  RadarFrame frame;
  std::vector<PointLabel> labels;
  double points = 0.0;
  for (auto _ : state) {
    if (!source.next(frame, labels)) state.SkipWithError("scenario ended");
    points += static_cast<double>(frame.points.size());
  }
  state.counters["points"] = points / static_cast<double>(state.iterations());
  state.SetItemsProcessed(state.iterations());
}

void BM_SynthesisAndChainIndoorDefault(benchmark::State& state) {
  simulated_source(state, "indoor_default");
}
BENCHMARK(BM_SynthesisAndChainIndoorDefault)->Unit(benchmark::kMillisecond);
void BM_SynthesisAndChainBackgroundSevere(benchmark::State& state) {
  simulated_source(state, "background_severe");
}
BENCHMARK(BM_SynthesisAndChainBackgroundSevere)->Unit(benchmark::kMillisecond);
void BM_SynthesisAndChainMultiDrone(benchmark::State& state) {
  simulated_source(state, "multi_drone");
}
BENCHMARK(BM_SynthesisAndChainMultiDrone)->Unit(benchmark::kMillisecond);

// Cost per moving scatterer: N point targets alone (no world parts, no noise); the slope of the
// time against N.
void BM_SynthesisPointTargets(benchmark::State& state) {
  const auto w = world("indoor_default");
  SimParams p = setup().sim;
  p.enable = {};
  p.enable.drone = p.enable.propellers = p.enable.multipath = p.enable.clutter = false;
  p.enable.distractors = p.enable.other_drones = p.enable.noise = false;
  p.max_dynamic_scatterers = 4096;
  RadarSimulator sim(w, setup().calib, setup().chirp, p, 1);
  std::vector<SimPointTarget> targets;
  for (int i = 0; i < state.range(0); ++i) {
    const Eigen::Vector3d u =
        Eigen::Vector3d(0.01 * (i % 40) - 0.2, 0.005 * i - 0.3, 1).normalized();
    targets.push_back({(1.0 + 0.04 * i) * u, (-2.0 + 0.02 * i) * u, 0.01, i});
  }
  sim.set_point_targets(targets);
  RadarCube cube;
  std::vector<ScattererTruth> truth;
  std::int64_t k = 0;
  for (auto _ : state) {
    sim.synthesize(frame_ns(k++), cube, truth);
    benchmark::DoNotOptimize(cube.samples.data());
  }
  state.counters["scatterers"] = static_cast<double>(state.range(0));
}
BENCHMARK(BM_SynthesisPointTargets)->Arg(0)->Arg(50)->Arg(200)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
