// Radar driver core throughput: one raw frame of the shipped 200 Hz profile through the host FMCW
// chain (target <= 1 ms on one core: the frame period is 5 ms), and UART TLV parsing (target
// >= 100 MB/s; the sensor sends 92 kB/s at 921600 baud).
#include <benchmark/benchmark.h>

#include <cmath>
#include <complex>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <random>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/uart_tlv_parser.hpp"
#include "mmeloc/radar_driver/uart_tlv_writer.hpp"

using namespace mmeloc::radar_driver;

namespace {

const std::string kSource = MMELOC_SOURCE_DIR;

// A frame of moving far-field point targets and receiver noise (a simple plane-wave model is enough
// to load the chain realistically; accuracy is the unit tests' business).
struct Target {
  double range_m, ux, uy, v_mps, amp;
};

RadarCube busy_frame(const ChirpConfig& c, const mmeloc::geometry::RadarAntennaGeometry& a,
                     const std::vector<Target>& targets) {
  RadarCube cube({c.num_loops, c.num_virtual_antennas(), c.num_adc_samples});
  std::mt19937 rng(5);
  std::normal_distribution<float> noise(0.0f, 3.0f);
  const double two_pi = 2 * std::numbers::pi;
  const double g = c.centre_frequency_hz() / a.design_frequency_hz;
  const std::vector<int> rx = c.rx_channels();
  const int n_rx = static_cast<int>(rx.size());
  for (int m = 0; m < c.num_loops; ++m) {
    for (int s = 0; s < c.chirps_per_loop(); ++s) {
      const auto& tx = a.tx[static_cast<std::size_t>(c.tx_order[static_cast<std::size_t>(s)])];
      for (int r = 0; r < n_rx; ++r) {
        const auto& e = a.rx[static_cast<std::size_t>(rx[static_cast<std::size_t>(r)])];
        const double px = tx.x_half_lambda + e.x_half_lambda,
                     py = tx.y_half_lambda + e.y_half_lambda;
        for (int n = 0; n < c.num_adc_samples; ++n) {
          std::complex<double> x = 0;
          for (const Target& t : targets) {
            const double t_s = (m * c.chirps_per_loop() + s) * c.chirp_period_s();
            const double d = t.range_m + t.v_mps * t_s;
            const double f_if = 2 * c.slope_hz_per_s * d / kSpeedOfLight;
            const double phase = two_pi * (2 * d / c.wavelength_m() + f_if * n / c.sample_rate_hz) -
                                 std::numbers::pi * g * (px * t.ux + py * t.uy);
            x += std::polar(t.amp, phase);
          }
          cube.at(m, s * n_rx + r, n) =
              std::complex<float>(x) + std::complex<float>(noise(rng), noise(rng));
        }
      }
    }
  }
  return cube;
}

// state.range(0) targets spread over range, angle and Doppler.
void BM_ProcessFrame200Hz(benchmark::State& state) {
  const ChirpConfig c = load_chirp_config(kSource + "/config/radar/iwr1843_200hz.cfg");
  const auto calib =
      mmeloc::geometry::load_calibration(kSource + "/config/calibration/pad_default.yaml");
  const ProcessingParams p =
      load_processing_params(kSource + "/config/radar/processing_default.yaml");
  FmcwProcessor chain(c, calib.radar, p);
  std::vector<Target> targets;
  for (int i = 0; i < state.range(0); ++i) {
    targets.push_back({1.0 + 0.45 * i, 0.5 * std::sin(i), 0.4 * std::cos(1.7 * i), -4.0 + 0.5 * i,
                       200.0 + 20 * i});
  }
  const RadarCube cube = busy_frame(c, calib.radar, targets);
  std::size_t points = 0;
  for (auto _ : state) {
    points = chain.process(cube).size();
    benchmark::DoNotOptimize(points);
  }
  state.counters["points"] = static_cast<double>(points);
  state.counters["samples"] = static_cast<double>(cube.samples.size());
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_ProcessFrame200Hz)->Arg(3)->Arg(16)->Unit(benchmark::kMicrosecond);

std::vector<std::uint8_t> synthetic_stream(int frames, int points) {
  std::vector<std::uint8_t> out;
  for (int f = 0; f < frames; ++f) {
    RadarFrame fr;
    fr.frame_number = static_cast<std::uint32_t>(f);
    for (int k = 0; k < points; ++k) {
      RadarPoint p;
      p.x = 0.01f * k;
      p.y = 0.02f * f;
      p.z = 1.0f + 0.1f * k;
      p.doppler = 0.1f;
      p.snr_db = 20.0f;
      p.noise_db = 60.0f;
      fr.points.push_back(p);
    }
    append_uart_packet(fr, out);
  }
  return out;
}

// Parsing as the node will: chunks of a serial read.
void parse_stream(benchmark::State& state, const std::vector<std::uint8_t>& bytes,
                  std::size_t chunk) {
  std::size_t frames = 0;
  UartTlvParser parser([&](const RadarFrame&) { ++frames; }, [](const UartParseError&) {});
  for (auto _ : state) {
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      parser.feed(std::span(bytes).subspan(i, std::min(chunk, bytes.size() - i)));
    }
    benchmark::DoNotOptimize(frames);
  }
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * bytes.size()));
  state.counters["errors"] = static_cast<double>(parser.stats().errors);
}

void BM_UartParse19Points(benchmark::State& state) {
  // 19 points per frame: the most the 200 Hz profile fits into 921600 baud
  static const auto bytes = synthetic_stream(2000, 19);
  parse_stream(state, bytes, static_cast<std::size_t>(state.range(0)));
}
BENCHMARK(BM_UartParse19Points)->Arg(64)->Arg(4096);

void BM_UartParseRealCapture(benchmark::State& state) {
  const std::string path = kSource +
                           "/../shared/data/real/ti_uart_xwr68xx_ti_toolbox/"
                           "xwr68xx_processed_stream_2019_12_04T21_44_51_663.dat";
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("real capture absent");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  const std::vector<std::uint8_t> bytes{std::istreambuf_iterator<char>(in),
                                        std::istreambuf_iterator<char>()};
  parse_stream(state, bytes, 4096);
}
BENCHMARK(BM_UartParseRealCapture);

}  // namespace

BENCHMARK_MAIN();
