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

/// Environment variable naming the simulated pad's shared epoch: the wall-clock instant
/// (CLOCK_REALTIME, ns since 1970) at which scenario time 0 is due. mmeloc-launch sets it for every
/// service of a launch, so that the simulated sources (world-sim, the drivers' simulators, the
/// simulated flight controller), each started and matched at its own moment, still emit the same
/// scenario instant at the same wall instant, as real sensors stamped by one pad clock do. Without
/// it each source anchors on its own first sample, and the tracker, which pairs an event slice only
/// with radar scans within radar.max_age_ms of it, would see streams offset by their start-up.
inline constexpr const char* kSimEpochVariable = "MMELOC_SIM_EPOCH_NS";

/// The shared epoch from the environment (nullopt when unset); a value that is not a positive
/// integer throws std::invalid_argument naming the variable.
std::optional<std::int64_t> sim_epoch_from_environment();

class Pacer {
 public:
  /// `epoch_realtime_ns`: sensor time 0 is due at that wall-clock instant (sim sources, see
  /// kSimEpochVariable); unset: the first call to due() anchors its stamp to now.
  explicit Pacer(PacingParams params, std::optional<std::int64_t> epoch_realtime_ns = std::nullopt)
      : params_(params), epoch_realtime_ns_(epoch_realtime_ns) {}
  /// Steady-clock instant at which data stamped `sensor_ns` is due; the first call anchors sensor
  /// time to now, or to the epoch. nullopt in kFast mode (never wait).
  std::optional<std::chrono::steady_clock::time_point> due(std::int64_t sensor_ns);

 private:
  PacingParams params_;
  std::optional<std::int64_t> epoch_realtime_ns_;
  bool anchored_ = false;
  std::int64_t sensor_anchor_ns_ = 0;
  std::chrono::steady_clock::time_point wall_anchor_{};
};

}  // namespace mmeloc::app
