#pragma once
// Replay pacing by the data's own timestamps: in real time, at a chosen rate, or as fast as
// possible. Simulated and recorded sources use it so that downstream services see sensor time and
// wall time advance together.

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::app {

struct PacingParams {
  enum class Mode { kRealtime, kFast, kRate };
  Mode mode = Mode::kRealtime;
  double rate = 1.0;  ///< [-] sensor seconds per wall second in kRate mode
};

/// Reads `pacing: {mode: realtime|fast|rate, rate: 2.0}` (the section is optional: real time).
PacingParams parse_pacing(const config::Reader& parent);
/// "realtime", "fast" or a rate such as "0.5" (command-line form); throws std::invalid_argument.
PacingParams pacing_from_string(const std::string& text);

class Pacer {
 public:
  explicit Pacer(PacingParams params) : params_(params) {}
  /// Steady-clock instant at which data stamped `sensor_ns` is due; the first call anchors sensor
  /// time to now. nullopt in kFast mode (never wait).
  std::optional<std::chrono::steady_clock::time_point> due(std::int64_t sensor_ns);

 private:
  PacingParams params_;
  bool anchored_ = false;
  std::int64_t sensor_anchor_ns_ = 0;
  std::chrono::steady_clock::time_point wall_anchor_{};
};

}  // namespace mmeloc::app
