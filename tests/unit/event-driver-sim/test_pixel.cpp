// GIVEN one DVS pixel WHEN its log intensity steps or ramps THEN it fires the events the model
// predicts in closed form: k events for a step of k thresholds (one refractory period apart), and
// events at the exact times a ramp, or the photoreceptor's exponential, crosses each threshold.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mmeloc/event_driver/sim_pixel.hpp"

namespace mmeloc::event_driver::sim {
namespace {

struct Fired {
  double t_us;
  bool on;
};

std::vector<Fired> run(PixelState& s, const PixelThresholds& c, double refractory_us,
                       double t_end_us) {
  std::vector<Fired> out;
  advance_pixel(s, c, refractory_us, t_end_us, [&](double t, bool on) { out.push_back({t, on}); });
  return out;
}

constexpr PixelThresholds kC{0.2f, 0.25f};

TEST(SimPixel, GivenNoFilterWhenLogIntensityStepsUpByKThresholdsThenKOnEventsRefractorySpaced) {
  for (const int k : {1, 3, 7}) {
    PixelState s;
    reset_pixel(s, 0.0, 2.0f, 0.0f);
    move_pixel_to(s, 1000.0);
    set_pixel_input(s, 2.0f + (static_cast<float>(k) + 0.5f) * kC.on, 0.0, 0.0f);
    const auto ev = run(s, kC, 100.0, 5000.0);
    ASSERT_EQ(ev.size(), static_cast<std::size_t>(k)) << "k = " << k;
    for (int i = 0; i < k; ++i) {
      EXPECT_TRUE(ev[i].on);
      EXPECT_NEAR(ev[i].t_us, 1000.0 + 100.0 * i, 1e-9);
    }
  }
}

TEST(SimPixel, GivenNoFilterWhenLogIntensityStepsDownByKThresholdsThenKOffEvents) {
  PixelState s;
  reset_pixel(s, 0.0, 3.0f, 0.0f);
  set_pixel_input(s, 3.0f - 4.5f * kC.off, 0.0, 0.0f);
  const auto ev = run(s, kC, 50.0, 5000.0);
  ASSERT_EQ(ev.size(), 4u);
  for (int i = 0; i < 4; ++i) {
    EXPECT_FALSE(ev[i].on);
    EXPECT_NEAR(ev[i].t_us, 50.0 * i, 1e-9);
  }
}

TEST(SimPixel, GivenJustUnderOneThresholdWhenStepsThenNoEvent) {
  PixelState s;
  reset_pixel(s, 0.0, 1.0f, 0.0f);
  set_pixel_input(s, 1.0f + 0.99f * kC.on, 0.0, 0.0f);
  EXPECT_TRUE(run(s, kC, 100.0, 1e6).empty());
  EXPECT_FALSE(pixel_pending(s, kC));
}

TEST(SimPixel, GivenNoFilterWhenInputRampsThenEventsAtTheRampsThresholdCrossings) {
  // u(t) = u0 + a (t - t0): the n-th ON event where u = ref + n C_on, t = t0 + n C_on / a.
  PixelState s;
  reset_pixel(s, 0.0, 1.0f, 0.0f);
  move_pixel_to(s, 200.0);
  const double rise_us = 2000.0, delta = 1.1;  // 5 and a half thresholds over 2 ms
  set_pixel_input(s, static_cast<float>(1.0 + delta), rise_us, 0.0f);
  const auto ev = run(s, kC, 10.0, 10000.0);
  const double a = static_cast<float>(delta / rise_us);  // the slope as stored
  ASSERT_EQ(ev.size(), 5u);
  for (int n = 1; n <= 5; ++n) {
    EXPECT_TRUE(ev[n - 1].on);
    EXPECT_NEAR(ev[n - 1].t_us, 200.0 + n * kC.on / a, 1e-3) << "event " << n;
  }
}

TEST(SimPixel, GivenFilterWhenLogIntensityStepsThenEventsAtTheExponentialsCrossings) {
  // y(t) = u + (y0 - u) e^{-(t - t0)/tau}: crosses y0 + n C at t0 + tau ln(D / (D - n C)).
  const float tau = 800.0f;
  const double D = 1.0;
  PixelState s;
  reset_pixel(s, 0.0, 0.5f, tau);
  set_pixel_input(s, static_cast<float>(0.5 + D), 0.0, tau);
  const auto ev = run(s, kC, 1.0, 1e5);
  ASSERT_EQ(ev.size(), 4u);  // 1.0 / 0.2: the fifth threshold is only reached asymptotically
  for (int n = 1; n <= 4; ++n) {
    const double expected = tau * std::log(D / (D - n * kC.on));
    EXPECT_NEAR(ev[n - 1].t_us, expected, 1e-2) << "event " << n;
  }
}

TEST(SimPixel, GivenFilterWhenInputRampsThenEveryEventLiesOnItsThreshold) {
  // A ramp through the low-pass has no closed-form inverse: check y(t_event) = ref0 + n C with
  // y from the closed form y = u0 + k t - k tau + k tau e^{-t/tau} (y0 = u0, during the ramp).
  const double tau = 500.0, u0 = 2.0, delta = 3.0, rise = 3000.0;
  PixelState s;
  reset_pixel(s, 0.0, static_cast<float>(u0), static_cast<float>(tau));
  set_pixel_input(s, static_cast<float>(u0 + delta), rise, static_cast<float>(tau));
  const double k = static_cast<float>(delta / rise);  // the slope as stored
  const auto ev = run(s, kC, 1.0, rise);
  ASSERT_GE(ev.size(), 10u);
  for (std::size_t n = 0; n < ev.size(); ++n) {
    const double t = ev[n].t_us;
    const double y = u0 + k * t - k * tau + k * tau * std::exp(-t / tau);
    EXPECT_NEAR(y, u0 + static_cast<double>(n + 1) * kC.on, 1e-5) << "event " << n;
    EXPECT_TRUE(ev[n].on);
  }
}

TEST(SimPixel, GivenRefractoryLongerThanSpacingWhenRampsThenEventsWaitForIt) {
  // 5.5 thresholds in 100 us, refractory 60 us: the first event at the first crossing, the rest
  // as soon as the refractory period allows (the input is past their thresholds by then).
  PixelState s;
  reset_pixel(s, 0.0, 0.0f, 0.0f);
  set_pixel_input(s, 1.1f, 100.0, 0.0f);
  const auto ev = run(s, kC, 60.0, 1000.0);
  ASSERT_EQ(ev.size(), 5u);
  EXPECT_NEAR(ev[0].t_us, kC.on / static_cast<double>(static_cast<float>(1.1 / 100.0)), 1e-3);
  for (std::size_t i = 1; i < ev.size(); ++i) EXPECT_NEAR(ev[i].t_us - ev[i - 1].t_us, 60.0, 1e-6);
}

TEST(SimPixel, GivenABladeLikeDipWhenShorterThanTheTimeConstantThenItLosesContrast) {
  // A dip of depth 1.0 lasting d reaches only 1 - e^{-d/tau} of it through the filter.
  for (const double d : {50.0, 400.0, 4000.0}) {
    PixelState s;
    reset_pixel(s, 0.0, 5.0f, 1000.0f);
    set_pixel_input(s, 4.0f, 0.0, 1000.0f);
    int off = 0;
    advance_pixel(s, kC, 1.0, d, [&](double, bool on) { off += on ? 0 : 1; });
    const double depth = 1.0 - std::exp(-d / 1000.0);
    EXPECT_EQ(off, static_cast<int>(std::floor(depth / kC.off))) << "dwell " << d;
  }
}

TEST(SimPixel, GivenStatesWhenAskedPendingThenOnlyUnfiredContrastOrRampsArePending) {
  PixelState s;
  reset_pixel(s, 0.0, 1.0f, 300.0f);
  EXPECT_FALSE(pixel_pending(s, kC));
  set_pixel_input(s, 1.5f, 0.0, 300.0f);
  EXPECT_TRUE(pixel_pending(s, kC));
  run(s, kC, 1.0, 1e6);
  EXPECT_FALSE(pixel_pending(s, kC));  // two events fired, 0.1 left: below a threshold
  set_pixel_input(s, 1.0f, 1000.0, 300.0f);
  EXPECT_TRUE(pixel_pending(s, kC));  // a ramp is under way
}

}  // namespace
}  // namespace mmeloc::event_driver::sim
