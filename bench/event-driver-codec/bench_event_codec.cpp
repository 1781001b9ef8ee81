// Throughput of the event codec on one core: EVT 3.0 / EVT 2.0 decoding and EVT 3.0 encoding of
// a generated stream shaped like an EVK4 scene (~3.7 Mev/s: half the events in row bursts that the
// EVT 3.0 vectors carry, half lone events), plus decoding of a real EVT 3.0 recording if present.
// Target: EVT 3.0 decoding >= 50 M events/s.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <vector>

#include "mmeloc/event_driver/evt2_decoder.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"

namespace ed = mmeloc::event_driver;

namespace {

constexpr ed::Geometry kGeometry{1280, 720};

// One second of scene: per microsecond, a burst of 2..10 adjacent pixels in one row (p = 0.5) or
// one or two lone events.
const std::vector<ed::Event>& scene() {
  static const std::vector<ed::Event> events = [] {
    std::vector<ed::Event> ev;
    std::mt19937 rng(42);
    std::uniform_int_distribution<int> xs(0, 1279 - 12);
    std::uniform_int_distribution<int> ys(0, 719);
    for (std::int64_t t = 0; t < 1'000'000; ++t) {
      if (rng() % 2 == 0) {
        const auto y = static_cast<std::uint16_t>(ys(rng));
        const auto p = static_cast<std::uint8_t>(rng() % 2);
        const int x0 = xs(rng);
        const int len = 2 + static_cast<int>(rng() % 9);
        for (int i = 0; i < len; ++i) ev.push_back({t, static_cast<std::uint16_t>(x0 + i), y, p});
      } else {
        const int n = 1 + static_cast<int>(rng() % 2);
        for (int i = 0; i < n; ++i) {
          ev.push_back({t, static_cast<std::uint16_t>(xs(rng)), static_cast<std::uint16_t>(ys(rng)),
                        static_cast<std::uint8_t>(rng() % 2)});
        }
      }
    }
    return ev;
  }();
  return events;
}

const std::vector<std::uint8_t>& evt3_stream() {
  static const std::vector<std::uint8_t> bytes = [] {
    std::vector<std::uint8_t> out;
    ed::Evt3Encoder(kGeometry).encode(scene(), out);
    return out;
  }();
  return bytes;
}

const std::vector<std::uint8_t>& evt2_stream() {
  static const std::vector<std::uint8_t> bytes = [] {
    std::vector<std::uint8_t> out;
    ed::Evt2Encoder(kGeometry).encode(scene(), out);
    return out;
  }();
  return bytes;
}

// What a real consumer does at least: look at every batch.
struct CountingSink {
  std::uint64_t events = 0;
  std::uint64_t sum_x = 0;
  void on_events(std::span<const ed::Event> batch) {
    events += batch.size();
    sum_x += batch.back().x;
  }
  void on_trigger(const ed::TriggerEvent&) {}
};

template <class Decoder>
void decode_in_chunks(benchmark::State& state, const std::vector<std::uint8_t>& bytes) {
  const std::size_t chunk = static_cast<std::size_t>(state.range(0));
  ed::DecoderOptions o;
  o.geometry = kGeometry;
  std::uint64_t total = 0;
  for (auto _ : state) {
    Decoder decoder(o);
    CountingSink sink;
    for (std::size_t i = 0; i < bytes.size(); i += chunk) {
      decoder.decode(bytes.data() + i, std::min(chunk, bytes.size() - i), sink);
    }
    decoder.finish(sink);
    benchmark::DoNotOptimize(sink.sum_x);
    total += sink.events;
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(total));
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes.size() * state.iterations()));
  state.counters["events"] = static_cast<double>(total / state.iterations());
}

void BM_Evt3Decode(benchmark::State& state) {
  decode_in_chunks<ed::Evt3Decoder>(state, evt3_stream());
}
BENCHMARK(BM_Evt3Decode)->Arg(1 << 20)->Arg(1 << 12)->Unit(benchmark::kMillisecond);

void BM_Evt2Decode(benchmark::State& state) {
  decode_in_chunks<ed::Evt2Decoder>(state, evt2_stream());
}
BENCHMARK(BM_Evt2Decode)->Arg(1 << 20)->Unit(benchmark::kMillisecond);

void BM_Evt3Encode(benchmark::State& state) {
  std::vector<std::uint8_t> out;
  out.reserve(evt3_stream().size());
  for (auto _ : state) {
    out.clear();
    ed::Evt3Encoder encoder(kGeometry);
    encoder.encode(scene(), out);
    benchmark::DoNotOptimize(out.data());
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(scene().size() * state.iterations()));
}
BENCHMARK(BM_Evt3Encode)->Unit(benchmark::kMillisecond);

// A real EVK3 Gen4.1 recording (mostly lone events, few vectors): the less favourable mix.
void BM_Evt3DecodeRealGen41(benchmark::State& state) {
  const auto path = std::filesystem::path(MMELOC_SOURCE_DIR) /
                    "../shared/data/real/evt3_gen41_expelliarmus/evt3_sample.raw";
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    state.SkipWithError("real recording not found");
    return;
  }
  std::vector<std::uint8_t> bytes((std::istreambuf_iterator<char>(in)),
                                  std::istreambuf_iterator<char>());
  bytes.erase(bytes.begin(), bytes.begin() + 166);  // its header
  decode_in_chunks<ed::Evt3Decoder>(state, bytes);
}
BENCHMARK(BM_Evt3DecodeRealGen41)->Arg(1 << 20)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
