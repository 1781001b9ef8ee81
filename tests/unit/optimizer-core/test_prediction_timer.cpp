// GIVEN the node's prediction timer (predict after 20 ms of silence, at 200 Hz)
// WHEN measurements, outputs and host times are fed in by hand
// THEN predictions are due exactly on the hand-worked timeline, stamped in the sensor clock, stop
//      after one Lost output and resume with the next measurement.
#include <gtest/gtest.h>

#include "mmeloc/optimizer/prediction_timer.hpp"

using mmeloc::optimizer::OutputParams;
using mmeloc::optimizer::PredictionTimer;
using mmeloc::optimizer::Status;

namespace {
constexpr std::int64_t kMs = 1'000'000;
constexpr std::int64_t kSensor0 = 5'000 * kMs;  // sensor clock of the last measurement
constexpr std::int64_t kHost0 = 77 * kMs;       // host clock when it arrived

PredictionTimer make_timer() {
  return PredictionTimer(OutputParams{.predict_after_s = 0.020, .predict_rate_hz = 200.0});
}
}  // namespace

TEST(PredictionTimer, GivenNoMeasurementYetThenNothingIsDue) {
  const PredictionTimer timer = make_timer();
  EXPECT_EQ(timer.period_ns(), 5 * kMs);
  EXPECT_FALSE(timer.due(10'000 * kMs).has_value());
}

TEST(PredictionTimer, GivenMeasurementsFlowingThenNothingIsDue) {
  PredictionTimer timer = make_timer();
  for (int k = 0; k < 10; ++k) {  // 1 kHz measurements, each answered at once
    timer.on_measurement(kSensor0 + k * kMs, kHost0 + k * kMs);
    timer.on_output(Status::Tracking, kHost0 + k * kMs);
    EXPECT_FALSE(timer.due(kHost0 + k * kMs + kMs / 2).has_value()) << k;
  }
}

TEST(PredictionTimer, GivenSilenceThenPredictionsAtTheRateStampedInTheSensorClock) {
  PredictionTimer timer = make_timer();
  timer.on_measurement(kSensor0, kHost0);
  timer.on_output(Status::Tracking, kHost0);
  EXPECT_FALSE(timer.due(kHost0 + 19 * kMs).has_value());  // not yet 20 ms of silence
  const auto first = timer.due(kHost0 + 20 * kMs);
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(*first, kSensor0 + 20 * kMs);  // sensor stamp advances with the host clock
  timer.on_output(Status::Degraded, kHost0 + 20 * kMs);
  EXPECT_FALSE(timer.due(kHost0 + 22 * kMs).has_value());  // 2 ms after an output: not due
  const auto second = timer.due(kHost0 + 25 * kMs);        // one 5 ms period later
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(*second, kSensor0 + 25 * kMs);
  // A poll that wakes a little early (within a tenth of the period) still counts.
  timer.on_output(Status::Degraded, kHost0 + 25 * kMs);
  EXPECT_TRUE(timer.due(kHost0 + 29 * kMs + kMs / 2 + 1).has_value());
  EXPECT_FALSE(timer.due(kHost0 + 29 * kMs).has_value());
}

TEST(PredictionTimer, GivenLostOutputThenSilentUntilTheNextMeasurement) {
  PredictionTimer timer = make_timer();
  timer.on_measurement(kSensor0, kHost0);
  timer.on_output(Status::Tracking, kHost0);
  timer.on_output(Status::Lost, kHost0 + 1000 * kMs);
  EXPECT_FALSE(timer.due(kHost0 + 1100 * kMs).has_value());
  EXPECT_FALSE(timer.due(kHost0 + 9000 * kMs).has_value());
  timer.on_measurement(kSensor0 + 9000 * kMs, kHost0 + 9000 * kMs);
  timer.on_output(Status::Tracking, kHost0 + 9000 * kMs);
  const auto again = timer.due(kHost0 + 9020 * kMs);
  ASSERT_TRUE(again.has_value());
  EXPECT_EQ(*again, kSensor0 + 9020 * kMs);
}
