// Speed of the simulated event camera on one core, in simulated seconds per CPU second (the
// counter sim_s_per_cpu_s; target > 1, i.e. at least real time, for the indoor default at its
// ~3 Mev/s), sliced in 1 ms as the event-driver does. Each scenario starts at a time its drone is
// fully in view; the first (settling) slice is outside the timed loop.
#include <benchmark/benchmark.h>

#include <memory>
#include <string>
#include <vector>

#include "mmeloc/event_driver/event_driver_params.hpp"
#include "mmeloc/event_driver/sim_camera.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace ed = mmeloc::event_driver;
namespace sim = mmeloc::event_driver::sim;

namespace {

std::string config(const std::string& rel) { return std::string(MMELOC_SOURCE_DIR) + "/" + rel; }

void simulate_scenario(benchmark::State& state, const std::string& scenario, double start_s) {
  const ed::EventDriverParams params =
      ed::load_event_driver_params(config("config/event-driver/event_driver.yaml"));
  const mmeloc::scenario::World world(
      mmeloc::scenario::load_scenario(config("config/scenarios/" + scenario + ".yaml")), 1);
  const auto cal =
      mmeloc::geometry::load_calibration(config("config/calibration/pad_default.yaml"));
  sim::EventCameraSimulator camera(world, cal, params.sim.camera, 1);
  constexpr std::int64_t kSliceUs = 1000;
  const std::int64_t chunk_us = static_cast<std::int64_t>(state.range(0)) * 1000;
  std::vector<ed::Event> events;
  std::vector<sim::EventLabel> labels;
  std::int64_t t = static_cast<std::int64_t>(start_s * 1e6);
  camera.simulate(t, t + kSliceUs, events, labels);
  t += kSliceUs;
  std::size_t n = 0;
  double simulated_s = 0.0;
  for (auto _ : state) {
    for (const std::int64_t end = t + chunk_us; t < end; t += kSliceUs) {
      camera.simulate(t, t + kSliceUs, events, labels);
      n += events.size();
    }
    simulated_s += static_cast<double>(chunk_us) * 1e-6;
    benchmark::DoNotOptimize(events.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(n));
  state.counters["sim_s_per_cpu_s"] = benchmark::Counter(simulated_s, benchmark::Counter::kIsRate);
  state.counters["Mev_per_sim_s"] = static_cast<double>(n) / simulated_s * 1e-6;
}

void BM_IndoorDefault(benchmark::State& s) { simulate_scenario(s, "indoor_default", 11.5); }
// The same flight at its lowest (3 m, the drone largest in the image: ~3.7 Mev/s).
void BM_IndoorDefaultLow(benchmark::State& s) { simulate_scenario(s, "indoor_default", 8.5); }
void BM_OutdoorDefault(benchmark::State& s) { simulate_scenario(s, "outdoor_default", 11.5); }
void BM_BackgroundSevere(benchmark::State& s) { simulate_scenario(s, "background_severe", 11.5); }
void BM_IlluminationWeak(benchmark::State& s) { simulate_scenario(s, "illumination_weak", 11.5); }

}  // namespace

// Argument: milliseconds simulated per iteration.
BENCHMARK(BM_IndoorDefault)->Arg(250)->Iterations(8)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IndoorDefaultLow)->Arg(250)->Iterations(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_OutdoorDefault)->Arg(250)->Iterations(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_BackgroundSevere)->Arg(250)->Iterations(4)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_IlluminationWeak)->Arg(250)->Iterations(4)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
