// Random but sensor-like event sets for round-trip tests: time-ordered, bursts of events in one
// row at one time (what the EVT 3.0 vectors encode), lone events, and optional long silences.
#pragma once

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include "mmeloc/event_driver/event.hpp"

namespace codec_test {

struct GeneratorParams {
  std::uint32_t width = 1280;
  std::uint32_t height = 720;
  std::size_t events = 20000;
  std::int64_t start_us = 0;
  double long_gap_probability = 0.0;  // per time step: jump by long_gap_us
  std::int64_t long_gap_us = 0;
  double triggers_per_step = 0.0;
};

inline void generate(std::uint32_t seed, const GeneratorParams& g,
                     std::vector<mmeloc::event_driver::Event>& events,
                     std::vector<mmeloc::event_driver::TriggerEvent>* triggers = nullptr) {
  using mmeloc::event_driver::Event;
  std::mt19937 rng(seed);
  std::uniform_int_distribution<int> dt(0, 40);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<std::uint32_t> xs(0, g.width - 1);
  std::uniform_int_distribution<std::uint32_t> ys(0, g.height - 1);
  std::int64_t t = g.start_us;
  while (events.size() < g.events) {
    t += dt(rng) < 30 ? 0 : dt(rng);
    if (u(rng) < 0.02) t += 5000 + dt(rng) * 1000;  // a few ms of quiet
    if (u(rng) < g.long_gap_probability) t += g.long_gap_us;
    if (triggers != nullptr && u(rng) < g.triggers_per_step) {
      triggers->push_back(
          {t, static_cast<std::uint8_t>(rng() % 16), static_cast<std::uint8_t>(rng() % 2)});
    }
    const int groups = 1 + static_cast<int>(rng() % 4);
    for (int k = 0; k < groups; ++k) {
      const auto y = static_cast<std::uint16_t>(ys(rng));
      const auto p = static_cast<std::uint8_t>(rng() % 2);
      if (u(rng) < 0.5) {
        events.push_back({t, static_cast<std::uint16_t>(xs(rng)), y, p});
        continue;
      }
      // A burst along the row: ascending x with gaps of 1..3 px and sometimes a wide gap.
      std::uint32_t x = xs(rng);
      const int len = 2 + static_cast<int>(rng() % 40);
      for (int i = 0; i < len && x < g.width; ++i) {
        events.push_back({t, static_cast<std::uint16_t>(x), y, p});
        x += 1 + (u(rng) < 0.8 ? 0 : rng() % 3) + (u(rng) < 0.05 ? 20 : 0);
      }
    }
  }
}

}  // namespace codec_test
