#pragma once
/// @file
/// When the node publishes a prediction instead of waiting for a measurement (issue: "the output
/// continues ... when both are silent"). A flight controller needs a location at > 150 Hz whether
/// or not the tracker is producing, so when no measurement has arrived for `predict_after_s` the
/// node extrapolates (Gajo::predict) at `predict_rate_hz` until the track is Lost, publishes that
/// Lost output once, and then waits for measurements again.
///
/// Two clocks meet here: measurements carry the pad's sensor clock (stamp_ns), the timer runs on
/// the host's monotonic clock. A prediction's stamp is the last measurement's stamp plus the host
/// time elapsed since it arrived, so it stays in the sensor clock the estimates live in.

#include <cstdint>
#include <optional>

#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::optimizer {

class PredictionTimer {
 public:
  explicit PredictionTimer(const OutputParams& params);

  /// A measurement with sensor stamp `stamp_ns` arrived at host time `host_ns`.
  void on_measurement(std::int64_t stamp_ns, std::int64_t host_ns);

  /// An output (measured or predicted) with `status` was published at host time `host_ns`.
  void on_output(Status status, std::int64_t host_ns);

  /// The sensor-clock stamp to predict at, if a prediction is due at host time `host_ns`.
  std::optional<std::int64_t> due(std::int64_t host_ns) const;

  /// [ns] host period at which the node should poll due().
  std::int64_t period_ns() const { return period_ns_; }

 private:
  std::int64_t after_ns_;
  std::int64_t period_ns_;
  bool have_measurement_ = false;
  std::int64_t measurement_stamp_ns_ = 0;
  std::int64_t measurement_host_ns_ = 0;
  std::int64_t last_output_host_ns_ = 0;
  bool lost_ = false;  // the last output was Lost: nothing more until a measurement
};

}  // namespace mmeloc::optimizer
