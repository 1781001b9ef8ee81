// GIVEN proposals (hand-made, or from a moving square of events through the grid detection) WHEN
// tracked by the Kalman/IoU tracker THEN one track per object with a stable id, the image
// velocity of the motion, and the documented birth/confirmation/death.
#include <gtest/gtest.h>

#include <set>

#include "mmeloc/tracker/box_tracker.hpp"
#include "mmeloc/tracker/grid_detector.hpp"

using mmeloc::tracker::Box;
using mmeloc::tracker::BoxTracker;
using mmeloc::tracker::GridDetector;
using mmeloc::tracker::GridParams;
using mmeloc::tracker::KalmanParams;
using mmeloc::tracker::Proposal;
using mmeloc::tracker::TrackState;

namespace {
constexpr std::int64_t kMs = 1'000'000;  // [ns]

Proposal proposal(double cx, double cy, double w, double h) {
  Proposal p;
  p.box = Box::from_centre(cx, cy, w, h);
  p.events = 100;
  return p;
}
}  // namespace

TEST(BoxTracker, GivenAMovingSquareOfEventsWhenTrackedThenOneTrackWithItsVelocity) {
  GridParams gp;
  gp.c_thres_events = 20;
  gp.c_dt_us = 5000;
  GridDetector grid(gp, 1280, 720);
  BoxTracker tracker(KalmanParams{});
  // A 30 x 30 px square whose every pixel fires once per 1 ms slice, moving at (400, -200) px/s.
  const double vx = 400.0, vy = -200.0;
  std::set<std::uint32_t> ids;
  for (int slice = 0; slice < 400; ++slice) {
    const double t_s = slice * 1e-3;
    const int x0 = static_cast<int>(std::lround(300.0 + vx * t_s));
    const int y0 = static_cast<int>(std::lround(500.0 + vy * t_s));
    const std::int64_t t_us = slice * 1000 + 500;
    for (int y = y0; y < y0 + 30; ++y) {
      for (int x = x0; x < x0 + 30; ++x) grid.add(t_us, x, y, (x + y) % 2);
    }
    const std::int64_t end_ns = (slice + 1) * kMs;
    tracker.update(end_ns, grid.detect(end_ns / 1000));
    for (const auto& t : tracker.tracks()) ids.insert(t.id);
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(ids.size(), 1u) << "the id never changed";
  EXPECT_EQ(tracker.created(), 1u);
  const auto& t = tracker.tracks()[0];
  EXPECT_EQ(t.state, TrackState::kConfirmed);
  EXPECT_NEAR(t.velocity().x(), vx, 0.05 * 400.0);
  EXPECT_NEAR(t.velocity().y(), vy, 0.05 * 400.0);
  // The window box is the union of the last c_dt of positions: 30 px + 5 ms of motion, centred
  // half a window behind the square.
  EXPECT_NEAR(t.box().w, 30.0 + 400.0 * 0.004, 3.0);
  const double square_cx = 300.0 + vx * 0.3995 + 14.5;
  EXPECT_NEAR(t.box().cx(), square_cx - vx * 0.002, 3.0);
}

TEST(BoxTracker, GivenAProposalWhenSeenConfirmHitsTimesThenConfirmedAndThenCoastsAndDies) {
  KalmanParams kp;
  kp.confirm_hits = 3;
  kp.max_misses = 4;
  BoxTracker tracker(kp);
  const Proposal p = proposal(100, 100, 40, 40);
  tracker.update(1 * kMs, std::span(&p, 1));
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kTentative);
  tracker.update(2 * kMs, std::span(&p, 1));
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kTentative);
  tracker.update(3 * kMs, std::span(&p, 1));
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kConfirmed);
  EXPECT_EQ(tracker.tracks()[0].hits, 3u);
  for (int miss = 1; miss <= 4; ++miss) {
    tracker.update((3 + miss) * kMs, {});
    ASSERT_EQ(tracker.tracks().size(), 1u);
    EXPECT_EQ(tracker.tracks()[0].state, TrackState::kCoasting) << miss;
  }
  tracker.update(8 * kMs, {});  // fifth miss > max_misses
  ASSERT_EQ(tracker.tracks().size(), 1u);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kLost);  // reported once
  tracker.update(9 * kMs, {});
  EXPECT_TRUE(tracker.tracks().empty());
  EXPECT_EQ(tracker.deleted(), 1u);
}

TEST(BoxTracker, GivenATentativeTrackWhenMissedTooOftenThenDeleted) {
  KalmanParams kp;
  kp.tentative_max_misses = 1;
  BoxTracker tracker(kp);
  const Proposal p = proposal(100, 100, 40, 40);
  tracker.update(1 * kMs, std::span(&p, 1));
  tracker.update(2 * kMs, {});
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kTentative);
  tracker.update(3 * kMs, {});
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kLost);
}

TEST(BoxTracker, GivenTwoProposalsWhenAssociatingThenTheLargerIouWinsAndTheOtherIsBorn) {
  BoxTracker tracker(KalmanParams{});
  const Proposal first = proposal(100, 100, 40, 40);
  tracker.update(1 * kMs, std::span(&first, 1));
  const std::uint32_t id = tracker.tracks()[0].id;
  // Next slice: one proposal overlaps by IoU 0.38, the other by 0.82 (both above 0.1).
  const Proposal both[2] = {proposal(118, 100, 40, 40), proposal(104, 100, 40, 40)};
  tracker.update(2 * kMs, both);
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_EQ(tracker.tracks()[0].proposal, 1);  // the nearer one
  EXPECT_EQ(tracker.tracks()[1].proposal, 0);  // the other starts a new track
  EXPECT_NE(tracker.tracks()[1].id, id);
}

TEST(BoxTracker, GivenNoOverlapWhenAssociatingThenANewTrack) {
  BoxTracker tracker(KalmanParams{});
  const Proposal a = proposal(100, 100, 20, 20);
  const Proposal b = proposal(300, 100, 20, 20);
  tracker.update(1 * kMs, std::span(&a, 1));
  tracker.update(2 * kMs, std::span(&b, 1));
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].proposal, -1);
  EXPECT_EQ(tracker.tracks()[1].proposal, 0);
}

// GIVEN a confirmed 40 x 40 track  WHEN an object crossing it merges with it into one proposal of
// four times its area  THEN the track does not take it (it coasts on its prediction), the merged
// proposal starts a track of its own, and the next proposal of the track's own size is its again
TEST(BoxTracker, GivenAConfirmedTrackWhenAMergedProposalFourTimesItsAreaComesThenItCoasts) {
  KalmanParams kp;
  kp.max_area_ratio = 2.0;
  BoxTracker tracker(kp);
  for (int k = 1; k <= 5; ++k) {
    const Proposal p = proposal(100, 100, 40, 40);
    tracker.update(k * kMs, std::span(&p, 1));
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  ASSERT_EQ(tracker.tracks()[0].state, TrackState::kConfirmed);
  const std::uint32_t id = tracker.tracks()[0].id;
  const Proposal merged = proposal(120, 120, 80, 80);  // IoU with the track 0.25 > 0.1
  tracker.update(6 * kMs, std::span(&merged, 1));
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kCoasting);
  EXPECT_EQ(tracker.tracks()[0].proposal, -1);
  EXPECT_EQ(tracker.tracks()[1].proposal, 0);
  EXPECT_NEAR(tracker.tracks()[0].box().cx(), 100.0, 0.5);
  const Proposal own = proposal(101, 100, 40, 40);
  tracker.update(7 * kMs, std::span(&own, 1));
  EXPECT_EQ(tracker.tracks()[0].proposal, 0);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kConfirmed);
}

// GIVEN a confirmed 300 x 300 px track of a '+' airframe WHEN its four rotor discs come as four
//       90 x 90 px proposals (the quiet body between them) and a ball far off as a fifth
// THEN the track takes all four discs (each wholly inside its predicted box; their bounding box
//      is the 300 x 300 airframe again) and only the ball starts a track; a lone disc inside the
//      box (1/11 of its area: the size gate) is not the airframe: the track coasts, the disc is
//      born
TEST(BoxTracker, GivenAnAirframeSplitIntoItsRotorDiscsWhenTrackedThenOneWholeAirframeTrack) {
  BoxTracker tracker(KalmanParams{});
  for (int k = 1; k <= 5; ++k) {
    const Proposal p = proposal(500, 400, 300, 300);
    tracker.update(k * kMs, std::span(&p, 1));
  }
  ASSERT_EQ(tracker.tracks().size(), 1u);
  ASSERT_EQ(tracker.tracks()[0].state, TrackState::kConfirmed);
  const std::uint32_t id = tracker.tracks()[0].id;
  const Proposal parts[5] = {proposal(500, 295, 90, 90), proposal(395, 400, 90, 90),
                             proposal(605, 400, 90, 90), proposal(500, 505, 90, 90),
                             proposal(900, 400, 40, 40)};
  tracker.update(6 * kMs, parts);
  ASSERT_EQ(tracker.tracks().size(), 2u);
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kConfirmed);
  EXPECT_GE(tracker.tracks()[0].proposal, 0);
  EXPECT_LE(tracker.tracks()[0].proposal, 3);
  const Box b = tracker.tracks()[0].box();
  EXPECT_NEAR(b.cx(), 500.0, 1.0);  // the discs' bounding box: x 350..650, y 250..550
  EXPECT_NEAR(b.cy(), 400.0, 1.0);
  EXPECT_NEAR(b.w, 300.0, 1.0);
  EXPECT_NEAR(b.h, 300.0, 1.0);
  EXPECT_EQ(tracker.tracks()[1].proposal, 4);  // the ball

  const Proposal lone = proposal(500, 295, 90, 90);
  tracker.update(7 * kMs, std::span(&lone, 1));
  EXPECT_EQ(tracker.tracks()[0].id, id);
  EXPECT_EQ(tracker.tracks()[0].state, TrackState::kCoasting);
  EXPECT_EQ(tracker.tracks()[0].proposal, -1);
  EXPECT_EQ(tracker.tracks().back().proposal, 0);
}

// What a box misses of the drone: hand-computed on a 1280 x 720 image.
TEST(BoxCoverage, GivenWholeClippedAndShrunkBoxesThenTheCentreVarianceIsHalfTheMissingSizeSquared) {
  using mmeloc::tracker::box_coverage;
  // a whole box, no size expected: nothing missing
  const auto whole = box_coverage(Box{100, 100, 200, 100}, 1280, 720, std::nullopt);
  EXPECT_FALSE(whole.clipped_x);
  EXPECT_FALSE(whole.clipped_y);
  EXPECT_EQ(whole.extra_var_px2, Eigen::Vector2d(0.0, 0.0));
  // the same box where the drone should be 300 px wide (an occluder hides 100 px of it): its
  // centre may be off by up to 50 px along x
  const auto occluded = box_coverage(Box{100, 100, 200, 100}, 1280, 720, Eigen::Vector2d(300, 100));
  EXPECT_FALSE(occluded.clipped_x);
  EXPECT_DOUBLE_EQ(occluded.extra_var_px2.x(), 50.0 * 50.0);
  EXPECT_DOUBLE_EQ(occluded.extra_var_px2.y(), 0.0);
  // a larger box than expected misses nothing
  EXPECT_EQ(box_coverage(Box{100, 100, 200, 100}, 1280, 720, Eigen::Vector2d(150, 80)).extra_var_px2,
            Eigen::Vector2d(0.0, 0.0));
  // touching the top border, 300 px tall, no size known: the drone may reach as far again beyond
  const auto top = box_coverage(Box{500, 0, 200, 300}, 1280, 720, std::nullopt);
  EXPECT_TRUE(top.clipped_y);
  EXPECT_FALSE(top.clipped_x);
  EXPECT_DOUBLE_EQ(top.extra_var_px2.y(), 150.0 * 150.0);
  EXPECT_DOUBLE_EQ(top.extra_var_px2.x(), 0.0);
  // filling the image's height where the drone should be 1000 px tall: 140 px off at most
  const auto filled = box_coverage(Box{300, 0, 700, 720}, 1280, 720, Eigen::Vector2d(650, 1000));
  EXPECT_TRUE(filled.clipped_y);
  EXPECT_DOUBLE_EQ(filled.extra_var_px2.y(), 140.0 * 140.0);
  EXPECT_DOUBLE_EQ(filled.extra_var_px2.x(), 0.0);
  EXPECT_DOUBLE_EQ(filled.centre_px.y(), 360.0);  // cut on both sides: which side is unknown
  // the right border
  EXPECT_TRUE(box_coverage(Box{1180, 300, 100, 50}, 1280, 720, std::nullopt).clipped_x);
}

TEST(BoxCoverage, GivenABoxCutByOneBorderAndTheDronesSizeThenItsCentreIsHalfTheSizeFromTheInnerEdge) {
  using mmeloc::tracker::box_coverage;
  // 300 px of a drone 400 px tall (spread 20 px) in view below the top border: its lower edge is
  // the box's, at y = 300, so its centre is at 300 - 200 = 100, uncertain by half the spread
  const auto top = box_coverage(Box{500, 0, 200, 300}, 1280, 720, Eigen::Vector2d(200, 400),
                                Eigen::Vector2d(10, 20));
  EXPECT_TRUE(top.clipped_y);
  EXPECT_DOUBLE_EQ(top.centre_px.y(), 100.0);
  EXPECT_DOUBLE_EQ(top.extra_var_px2.y(), 10.0 * 10.0);
  EXPECT_DOUBLE_EQ(top.centre_px.x(), 600.0);  // whole along x
  EXPECT_DOUBLE_EQ(top.extra_var_px2.x(), 0.0);
  // the same at the right border: 80 px in view of a 200 px wide drone starting at x = 1200
  const auto right = box_coverage(Box{1200, 300, 80, 100}, 1280, 720, Eigen::Vector2d(200, 100),
                                  Eigen::Vector2d(8, 4));
  EXPECT_DOUBLE_EQ(right.centre_px.x(), 1300.0);
  EXPECT_DOUBLE_EQ(right.extra_var_px2.x(), 4.0 * 4.0);
  EXPECT_DOUBLE_EQ(right.centre_px.y(), 350.0);
}
