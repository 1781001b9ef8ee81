// GIVEN a synthetic propeller (a rotating two-blade line over a disc, both polarities) and a
// one-polarity moving edge (a thrown ball's leading edge), filtered by the SAE, WHEN binned into
// the 5 x 5 px micro-motion histogram THEN the disc's bins are many-event, balanced propeller
// bins and the edge's are not.
#include <gtest/gtest.h>

#include "mmeloc/tracker/micro_motion.hpp"
#include "mmeloc/tracker/sae_filter.hpp"
#include "synthetic.hpp"

using mmeloc::tracker::Box;
using mmeloc::tracker::EventFilterResult;
using mmeloc::tracker::MicroMotionHistogram;
using mmeloc::tracker::MicroMotionParams;
using mmeloc::tracker::SaeFilter;
using mmeloc::tracker::SaeParams;
namespace test = mmeloc::tracker::test;

namespace {
constexpr int kW = 640, kH = 480;

// SAE-filters time-sorted events into the histogram; returns the number kept.
std::size_t filter_into(std::vector<test::Event>& events, MicroMotionHistogram& h) {
  test::sort_by_time(events);
  SaeFilter sae(SaeParams{}, kW, kH);
  std::size_t kept = 0;
  for (const auto& e : events) {
    if (sae.process(e.t_us, e.x, e.y, e.p) == EventFilterResult::kKept) {
      h.add(e.t_us, e.x, e.y, e.p);
      ++kept;
    }
  }
  return kept;
}
}  // namespace

TEST(MicroMotion, GivenASpinningPropellerWhenBinnedThenItsBinsAreBalancedPropellerBins) {
  // R = 30 px, 2 blades at 100 rev/s: a blade passes each pixel every 5 ms, two passes (4
  // events per pixel, 100 per full bin) in the 10 ms window.
  test::Disc d;
  d.cx = 200.0;
  d.cy = 150.0;
  d.radius_px = 30.0;
  std::vector<test::Event> ev;
  test::emit_disc(d, 0, 20000, kW, kH, ev);
  MicroMotionHistogram h(MicroMotionParams{}, kW, kH);
  filter_into(ev, h);
  h.advance(20000);

  const auto r = h.analyse(Box::from_centre(200, 150, 64, 64));
  // Bins lying wholly inside the disc (corners within 30 px): all must be propeller bins.
  int inside = 0, inside_propeller = 0;
  for (int by = 0; by < h.rows(); ++by) {
    for (int bx = 0; bx < h.cols(); ++bx) {
      bool all_in = true;
      for (int cy : {by * 5, by * 5 + 4}) {
        for (int cx : {bx * 5, bx * 5 + 4}) {
          all_in = all_in && std::hypot(cx - d.cx, cy - d.cy) <= d.radius_px;
        }
      }
      if (!all_in) continue;
      ++inside;
      const std::uint32_t on = h.on(bx, by), off = h.off(bx, by);
      if (h.is_propeller(on, off)) ++inside_propeller;
      EXPECT_GE(on + off, 80u) << bx << "," << by;
      EXPECT_NEAR(static_cast<double>(on) / (on + off), 0.5, 0.1) << bx << "," << by;
    }
  }
  EXPECT_GT(inside, 80);  // ~pi 30^2 / 25 = 113 bins, minus the rim
  EXPECT_EQ(inside_propeller, inside);
  EXPECT_GT(r.score, 0.85);
  EXPECT_GE(r.propeller_bins, static_cast<std::uint32_t>(inside));
}

TEST(MicroMotion, GivenAOnePolarityMovingEdgeWhenBinnedThenNoPropellerBins) {
  // A ball's leading edge at 2000 px/s over rows 100..130; each crossing a burst of 3 ON events
  // 50 us apart (thinned to one by T_k).
  std::vector<test::Event> ev;
  test::emit_moving_edge(300.0, 2000.0, 100, 130, 400, 0, 30000, 3, ev);
  MicroMotionHistogram h(MicroMotionParams{}, kW, kH);
  const std::size_t kept = filter_into(ev, h);
  EXPECT_LT(kept, ev.size() / 2);  // bursts thinned
  h.advance(30000);
  const auto r = h.analyse(Box{299.5, 99.5, 101.0, 31.0});
  EXPECT_GT(r.events, 50u);  // the window holds the last 20 px of the sweep
  EXPECT_EQ(r.propeller_bins, 0u);
  EXPECT_DOUBLE_EQ(r.score, 0.0);
}

TEST(MicroMotion, GivenASteadilyBrighteningPatchWhenBinnedThenManyEventsButNoPropellerBins) {
  // A light coming on (or a shadow receding) over 40 x 40 px: every pixel fires ON every 1.5 ms
  // (past T_k, so all are kept): ~6 x 25 = 160 events per bin per window - far above the count
  // threshold - but all ON.
  std::vector<test::Event> ev;
  for (std::int64_t t = 0; t < 30000; t += 1500) {
    for (int y = 200; y < 240; ++y) {
      for (int x = 100; x < 140; ++x) {
        ev.push_back(
            {t + (x + y) % 7, static_cast<std::uint16_t>(x), static_cast<std::uint16_t>(y), 1});
      }
    }
  }
  MicroMotionHistogram h(MicroMotionParams{}, kW, kH);
  filter_into(ev, h);
  h.advance(30000);
  const auto r = h.analyse(Box{99.5, 199.5, 40.0, 40.0});
  EXPECT_GT(r.events, 40u * 40u * 5u);
  EXPECT_GE(h.on(22, 42), 100u);  // a bin inside the patch
  EXPECT_EQ(r.propeller_bins, 0u);
  EXPECT_DOUBLE_EQ(r.score, 0.0);
}

TEST(MicroMotion, GivenHandPlacedCountsWhenClassifiedThenCountAndBalanceDecide) {
  MicroMotionParams p;  // bin_min_events 40, ON share in [0.3, 0.7]
  MicroMotionHistogram h(p, kW, kH);
  for (int i = 0; i < 30; ++i) {
    h.add(100, 12, 17, 1);  // bin (2, 3)
    h.add(100, 13, 18, 0);
  }
  for (int i = 0; i < 50; ++i) h.add(100, 52, 17, 1);  // bin (10, 3): 50 ON
  for (int i = 0; i < 10; ++i) h.add(100, 52, 17, 0);  //              10 OFF
  for (int i = 0; i < 15; ++i) {
    h.add(100, 92, 17, 1);  // bin (18, 3): balanced but only 30
    h.add(100, 92, 17, 0);
  }
  EXPECT_EQ(h.on(2, 3), 30u);
  EXPECT_EQ(h.off(2, 3), 30u);
  EXPECT_TRUE(h.is_propeller(h.on(2, 3), h.off(2, 3)));
  EXPECT_FALSE(h.is_propeller(h.on(10, 3), h.off(10, 3)));  // ON share 0.83
  EXPECT_FALSE(h.is_propeller(h.on(18, 3), h.off(18, 3)));  // 30 < 40
  const auto r = h.analyse(Box{9.5, 14.5, 90.0, 6.0});
  EXPECT_EQ(r.events, 150u);
  EXPECT_EQ(r.propeller_events, 60u);
  EXPECT_EQ(r.propeller_bins, 1u);
  EXPECT_DOUBLE_EQ(r.score, 60.0 / 150.0);
  h.advance(10100);  // 100 <= 10100 - 10000: expired
  EXPECT_EQ(h.on(2, 3), 0u);
  EXPECT_TRUE(h.window().empty());
}
