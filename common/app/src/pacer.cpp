#include "mmeloc/app/pacer.hpp"

#include "mmeloc/config/reader.hpp"

#include <cstdlib>
#include <stdexcept>
#include <string>

namespace mmeloc::app {

PacingParams parse_pacing(const config::Reader& parent) {
  PacingParams p;
  const auto r = parent.optional_section("pacing");
  if (!r) return p;
  const std::string mode = r->choice("mode", {"realtime", "fast", "rate"});
  if (mode == "fast") p.mode = PacingParams::Mode::kFast;
  if (mode == "rate") {
    p.mode = PacingParams::Mode::kRate;
    p.rate = r->required<double>("rate", {1e-3, 1e3});
  }
  return p;
}

PacingParams pacing_from_string(const std::string& text) {
  PacingParams p;
  if (text == "realtime") return p;
  if (text == "fast") {
    p.mode = PacingParams::Mode::kFast;
    return p;
  }
  std::size_t used = 0;
  double rate = 0.0;
  try {
    rate = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || !(rate >= 1e-3 && rate <= 1e3)) {
    throw std::invalid_argument("pacing '" + text +
                                "': expected realtime, fast or a rate in [0.001, 1000]");
  }
  p.mode = PacingParams::Mode::kRate;
  p.rate = rate;
  return p;
}

std::optional<std::int64_t> sim_epoch_from_environment() {
  const char* text = std::getenv(kSimEpochVariable);
  if (text == nullptr || *text == '\0') return std::nullopt;
  std::size_t used = 0;
  long long value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != std::string(text).size() || value <= 0) {
    throw std::invalid_argument(std::string(kSimEpochVariable) + "='" + text +
                                "': expected the wall-clock epoch in ns since 1970");
  }
  return value;
}

std::optional<std::chrono::steady_clock::time_point> Pacer::due(std::int64_t sensor_ns) {
  if (params_.mode == PacingParams::Mode::kFast) return std::nullopt;
  const auto now = std::chrono::steady_clock::now();
  if (!anchored_) {
    anchored_ = true;
    if (epoch_realtime_ns_) {
      // Sensor time 0 at the epoch: the steady-clock instant of that wall-clock instant.
      const std::int64_t realtime_now_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(
              std::chrono::system_clock::now().time_since_epoch())
              .count();
      sensor_anchor_ns_ = 0;
      wall_anchor_ = now + std::chrono::nanoseconds(*epoch_realtime_ns_ - realtime_now_ns);
    } else {
      sensor_anchor_ns_ = sensor_ns;
      wall_anchor_ = now;
    }
  }
  const double rate = params_.mode == PacingParams::Mode::kRate ? params_.rate : 1.0;
  const auto offset = std::chrono::nanoseconds(
      static_cast<std::int64_t>(static_cast<double>(sensor_ns - sensor_anchor_ns_) / rate));
  return wall_anchor_ + offset;
}

}  // namespace mmeloc::app
