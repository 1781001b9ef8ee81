// GIVEN kept events placed by hand WHEN the grid detection runs THEN the active cells (more than
// c_thres events in c_dt) form the clusters, with the boxes, counts and polarity counts computed
// by hand below.
#include <gtest/gtest.h>

#include <vector>

#include "mmeloc/tracker/grid_detector.hpp"

using mmeloc::tracker::Box;
using mmeloc::tracker::GridDetector;
using mmeloc::tracker::GridParams;
using mmeloc::tracker::Proposal;

namespace {
GridParams params(double merge_gap_ratio = 0.0, double rotor_band_max_spacing = 0.0) {
  GridParams p;
  p.rotor_band_max_spacing = rotor_band_max_spacing;
  p.c_w_px = 16;
  p.c_h_px = 16;
  p.c_thres_events = 5;
  p.c_dt_us = 5000;
  p.link_radius_cells = 1;
  p.merge_gap_ratio = merge_gap_ratio;
  return p;
}

// One event per pixel of [x0, x1] x [y0, y1] at time t; ON where x is even.
void fill(GridDetector& g, int x0, int x1, int y0, int y1, std::int64_t t) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) g.add(t, x, y, x % 2 == 0 ? 1 : 0);
  }
}
// The proposals of two filled rectangles [x0, x1] x [y0, y1] on a 320 x 320 sensor.
struct Rect {
  int x0, x1, y0, y1;
};
std::vector<Proposal> detect_two(const GridParams& p, Rect a, Rect b) {
  GridDetector g(p, 320, 320);
  fill(g, a.x0, a.x1, a.y0, a.y1, 10);
  fill(g, b.x0, b.x1, b.y0, b.y1, 10);
  return g.detect(100);
}
}  // namespace

TEST(GridDetector, GivenTwoSeparatedBlobsWhenDetectedThenTwoClustersWithTheirTightBoxes) {
  GridDetector g(params(), 320, 240);
  // Blob A: x 20..39, y 10..29 (cells columns 1-2, rows 0-1); blob B: x 100..109, y 60..79
  // (column 6, rows 3-4). Every cell they touch holds at least 6 x 8 = 48 > 5 events.
  fill(g, 20, 39, 10, 29, 1000);
  fill(g, 100, 109, 60, 79, 1500);
  const std::vector<Proposal>& p = g.detect(2000);
  ASSERT_EQ(p.size(), 2u);
  // Row-major order of the first cell: A (row 0) before B (row 3).
  EXPECT_EQ(p[0].box, (Box{19.5, 9.5, 20.0, 20.0}));
  EXPECT_DOUBLE_EQ(p[0].box.cx(), 29.5);  // (20 + 39) / 2
  EXPECT_DOUBLE_EQ(p[0].box.cy(), 19.5);  // (10 + 29) / 2
  EXPECT_EQ(p[0].events, 400u);
  EXPECT_EQ(p[0].on_events, 200u);  // even x: 10 of 20 columns
  EXPECT_EQ(p[0].cells, 4u);
  EXPECT_EQ(p[1].box, (Box{99.5, 59.5, 10.0, 20.0}));
  EXPECT_EQ(p[1].events, 200u);
  EXPECT_EQ(p[1].on_events, 100u);
  EXPECT_EQ(p[1].cells, 2u);
}

TEST(GridDetector, GivenCellWithExactlyCthresEventsWhenDetectedThenNotActive) {
  GridDetector g(params(), 320, 240);
  for (int i = 0; i < 5; ++i) g.add(100, 40 + i, 40, 1);  // cell (2, 2): 5 events, not > 5
  EXPECT_TRUE(g.detect(200).empty());
  g.add(150, 45, 40, 1);  // the sixth
  const auto& p = g.detect(200);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].box, (Box{39.5, 39.5, 6.0, 1.0}));
}

TEST(GridDetector, GivenEventsOlderThanCdtWhenDetectedThenExpired) {
  GridDetector g(params(), 320, 240);
  fill(g, 20, 39, 10, 29, 1000);
  EXPECT_EQ(g.detect(5999).size(), 1u);  // 1000 > 5999 - 5000: still in the window
  EXPECT_TRUE(g.detect(6000).empty());   // 1000 <= 6000 - 5000: out
  EXPECT_EQ(g.cell_count(1, 0), 0u);
  EXPECT_EQ(g.window_size(), 0u);
}

TEST(GridDetector, GivenCellsTouchingAtACornerWhenDetectedThenOneCluster) {
  GridDetector g(params(), 320, 240);
  fill(g, 16, 23, 16, 23, 10);  // cell (1, 1)
  fill(g, 32, 39, 32, 39, 10);  // cell (2, 2): diagonal neighbour
  const auto& p = g.detect(100);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].box, (Box{15.5, 15.5, 24.0, 24.0}));
  EXPECT_EQ(p[0].cells, 2u);
}

TEST(GridDetector, GivenTwoHalvesOfOneObjectWhenMergeRatioSetThenOneProposal) {
  // Two 32 x 40 px blobs (x 0..31 and 64..95, cells 0-1 and 4-5): cells 2-3 stay empty, so plain
  // connectivity sees two clusters 32 px apart; 32 <= 1.0 x 40 (the smaller one's larger side).
  GridDetector plain(params(0.0), 320, 240);
  GridDetector merging(params(1.0), 320, 240);
  for (GridDetector* g : {&plain, &merging}) {
    fill(*g, 0, 31, 100, 139, 10);
    fill(*g, 64, 95, 100, 139, 10);
  }
  EXPECT_EQ(plain.detect(100).size(), 2u);
  const auto& m = merging.detect(100);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].box, (Box{-0.5, 99.5, 96.0, 40.0}));
  EXPECT_EQ(m[0].events, 2560u);
  EXPECT_EQ(m[0].on_events, 1280u);
}

TEST(GridDetector, GivenObjectsFartherThanTheMergeGapWhenDetectedThenKeptApart) {
  GridDetector g(params(0.5), 320, 240);
  fill(g, 0, 39, 100, 139, 10);
  fill(g, 100, 139, 100, 139, 10);  // gap 60 > 20
  EXPECT_EQ(g.detect(100).size(), 2u);
}

// GIVEN a multirotor's front and rear rotor pairs seen from below: two 64 x 32 px bands (each a
//       disc diameter thick) whose centres are 78 px apart, 2.44 thicknesses; the gap between
//       them (46 px) is beyond merge_gap_ratio 0.5 x 64 = 32 px
// WHEN detected with rotor_band_max_spacing 3 THEN one proposal spanning both; at 4 thicknesses
//      apart, or for two round blobs at the same spacing (no rotor pair is round), two
TEST(GridDetector, GivenTwoParallelRotorBandsWhenDetectedThenOneAirframeWhatevertheGapRatio) {
  const Rect front{0, 63, 100, 131}, rear{0, 63, 178, 209};
  const std::vector<Proposal> m = detect_two(params(0.5, 3.0), front, rear);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].box, (Box{-0.5, 99.5, 64.0, 110.0}));
  EXPECT_EQ(m[0].events, 2u * 64u * 32u);
  EXPECT_EQ(detect_two(params(0.5, 0.0), front, rear).size(), 2u);  // without the rule
  // Centres 128 px = 4 thicknesses apart.
  EXPECT_EQ(detect_two(params(0.5, 3.0), front, {0, 63, 228, 259}).size(), 2u);
  // 32 x 32 blobs: gap 46 > 16, not elongated.
  EXPECT_EQ(detect_two(params(0.5, 3.0), {0, 31, 100, 131}, {0, 31, 178, 209}).size(), 2u);
}

// GIVEN the same airframe yawed a quarter turn: two 32 x 64 px vertical bands side by side
// WHEN detected THEN one proposal; bands of unlike length (64 and 128 px: not congruent), two
TEST(GridDetector, GivenVerticalRotorBandsWhenDetectedThenJoinedOnlyWhenCongruent) {
  const std::vector<Proposal> m =
      detect_two(params(0.5, 3.0), {100, 131, 0, 63}, {178, 209, 0, 63});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].box, (Box{99.5, -0.5, 110.0, 64.0}));
  EXPECT_EQ(detect_two(params(0.5, 3.0), {100, 131, 0, 63}, {178, 209, 0, 127}).size(), 2u);
}
