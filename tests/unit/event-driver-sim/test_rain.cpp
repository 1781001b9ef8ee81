// GIVEN rain of a known rate in front of the EVK4's view WHEN the rain model runs THEN drops fire
// from the distance the contrast threshold sets (hand-computed), their number follows the
// Marshall-Palmer flux (integrated here independently), every pixel a drop enters it also leaves
// (OFF then ON, balanced), and a drop too faint for the threshold never fires.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <numbers>
#include <utility>

#include "mmeloc/event_driver/sim_rain.hpp"
#include "mmeloc/geometry/calibration.hpp"

using mmeloc::event_driver::sim::RainEvent;
using mmeloc::event_driver::sim::RainModel;

namespace {

// The pad's EVK4 as calibrated: 1280 x 720, fx = fy = 1471.9 px, principal point at the centre.
mmeloc::geometry::CameraIntrinsics evk4() {
  return mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml").camera;
}

mmeloc::scenario::Rain rain(double rate) {
  mmeloc::scenario::Rain r;
  r.rate_mm_per_h = rate;
  return r;
}

// Drops entering the view per second, from the published formulas: N(D) = 8000 exp(-L D)
// [m^-3 mm^-1], L = 4.1 R^-0.21, v = 3.78 D^0.67 [m/s], through the view's section at z_vis(D)
// (Simpson's rule over 0.5-5 mm).
double flux_per_s(double rate, double z_vis_per_mm) {
  const double L = 4.1 * std::pow(rate, -0.21);
  const double sx = 1280.0 / 1471.9, sy = 720.0 / 1471.9;
  auto f = [&](double d) {
    const double z = z_vis_per_mm * d;
    return 8000.0 * std::exp(-L * d) * 3.78 * std::pow(d, 0.67) * (z * sx) * (z * sy);
  };
  const int n = 900;
  const double a = 0.5, b = 5.0, h = (b - a) / n;
  double s = f(a) + f(b);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * f(a + i * h);
  return s * h / 3.0;
}

}  // namespace

TEST(Rain, GivenTheThresholdAndContrastThenDropsFireFromTheDistanceWhereTheyFillEnoughOfAPixel) {
  // c = 0.75 (ground of reflectance 0.25 under a sky of luminance factor 1), theta = 0.25:
  // fill = (1 - e^-0.25) / 0.75 = 0.294929, d = sqrt(4 fill / pi) = 0.612795 px,
  // z_vis = f D / d = 1471.9 x 1 mm / 0.612795 = 2.40195 m, proportional to D.
  const RainModel m(rain(4.0), evk4(), 0.75, 0.25, 1);
  EXPECT_NEAR(m.visible_from_m(1.0), 2.40195, 1e-4);
  EXPECT_NEAR(m.visible_from_m(2.0), 2.0 * m.visible_from_m(1.0), 1e-12);
}

TEST(Rain, GivenRainRatesThenTheDropsInViewFollowTheMarshallPalmerFlux) {
  for (double rate : {1.0, 4.0, 16.0}) {
    const RainModel m(rain(rate), evk4(), 0.75, 0.25, 1);
    const double expected = flux_per_s(rate, m.visible_from_m(1.0));
    EXPECT_NEAR(m.drops_per_s(), expected, 0.01 * expected) << rate;
  }
  // heavier rain, more drops: the flux grows with the rate
  EXPECT_GT(RainModel(rain(16.0), evk4(), 0.75, 0.25, 1).drops_per_s(),
            2.0 * RainModel(rain(4.0), evk4(), 0.75, 0.25, 1).drops_per_s());
}

TEST(Rain, GivenASecondOfRainThenEveryPixelEnteredIsLeftAndTheDropsCountMatchesTheRate) {
  RainModel m(rain(4.0), evk4(), 0.75, 0.25, 7);
  std::vector<RainEvent> ev;
  const double step_us = 8000.0;
  for (double t = 0.0; t < 1e6; t += step_us) m.step(t, t + step_us, ev);
  ASSERT_FALSE(ev.empty());
  // Per pixel the events alternate OFF (drop in) ... ON (drop out): the running balance of each
  // pixel never goes above zero (no ON before its OFF) and ends at 0 but for the drops in view.
  std::map<std::pair<int, int>, long> balance;
  long unmatched = 0;
  for (const RainEvent& e : ev) {
    ASSERT_LT(e.x, 1280);
    ASSERT_LT(e.y, 720);
    ASSERT_GE(e.t_us, 0);
    ASSERT_LE(e.t_us, 1'000'000);
    long& b = balance[{e.x, e.y}];
    b += e.p ? 1 : -1;
    if (b > 0) ++unmatched;
  }
  EXPECT_EQ(unmatched, 0);
  long open = 0;
  for (const auto& [px, b] : balance) open -= b;
  EXPECT_GE(open, 0);
  EXPECT_LE(open, static_cast<long>(4 * m.live_drops()));  // at most 4 events per crossing
  // Drops born over 1 s: each pixel a drop enters starts with an OFF; at least one per drop.
  long offs = 0;
  for (const RainEvent& e : ev) offs += e.p == 0;
  EXPECT_GT(offs, static_cast<long>(0.9 * m.drops_per_s()));
}

TEST(Rain, GivenTheSameKeyThenTheSameDropsAndAnotherKeyOthers) {
  auto run = [](std::uint64_t key) {
    RainModel m(rain(4.0), evk4(), 0.75, 0.25, key);
    std::vector<RainEvent> ev;
    for (double t = 0.0; t < 0.2e6; t += 8000.0) m.step(t, t + 8000.0, ev);
    return ev;
  };
  const auto a = run(3), b = run(3), c = run(4);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].t_us, b[i].t_us);
    EXPECT_EQ(a[i].x, b[i].x);
  }
  EXPECT_NE(a.size(), c.size());
}

TEST(Rain, GivenADropContrastBelowTheThresholdThenNoDropEverFires) {
  // 1 - e^-0.25 = 0.221: a drop of contrast 0.2 darkens a full pixel by less than the threshold
  RainModel m(rain(50.0), evk4(), 0.2, 0.25, 1);
  EXPECT_EQ(m.drops_per_s(), 0.0);
  std::vector<RainEvent> ev;
  m.step(0.0, 1e5, ev);
  EXPECT_TRUE(ev.empty());
  EXPECT_THROW(RainModel(rain(4.0), evk4(), 1.5, 0.25, 1), std::invalid_argument);
}
