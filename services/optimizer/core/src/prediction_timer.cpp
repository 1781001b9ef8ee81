#include "mmeloc/optimizer/prediction_timer.hpp"

#include <cmath>

namespace mmeloc::optimizer {

PredictionTimer::PredictionTimer(const OutputParams& params)
    : after_ns_(static_cast<std::int64_t>(std::llround(params.predict_after_s * 1e9))),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / params.predict_rate_hz))) {}

void PredictionTimer::on_measurement(std::int64_t stamp_ns, std::int64_t host_ns) {
  have_measurement_ = true;
  measurement_stamp_ns_ = stamp_ns;
  measurement_host_ns_ = host_ns;
}

void PredictionTimer::on_output(Status status, std::int64_t host_ns) {
  last_output_host_ns_ = host_ns;
  lost_ = status == Status::Lost;
}

std::optional<std::int64_t> PredictionTimer::due(std::int64_t host_ns) const {
  if (!have_measurement_ || lost_) return std::nullopt;
  const std::int64_t silent_ns = host_ns - measurement_host_ns_;
  if (silent_ns < after_ns_) return std::nullopt;
  // One period after the previous output, measured or predicted (a small tolerance for the
  // poll's jitter, so that polling at the period does not skip every other tick).
  if (host_ns - last_output_host_ns_ < period_ns_ - period_ns_ / 10) return std::nullopt;
  return measurement_stamp_ns_ + silent_ns;
}

}  // namespace mmeloc::optimizer
