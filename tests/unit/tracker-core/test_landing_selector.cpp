// GIVEN drone candidates with hand-set motion WHEN the landing drone is chosen THEN descending
// beats moving beats hovering, the choice is kept against challengers for switch_slices, a single
// drone is the landing one at once, and several wait until their motion is known.
#include <gtest/gtest.h>

#include <vector>

#include "mmeloc/tracker/landing_selector.hpp"

using mmeloc::tracker::LandingCandidate;
using mmeloc::tracker::LandingParams;
using mmeloc::tracker::LandingSelector;
using mmeloc::tracker::MotionClass;

namespace {
LandingCandidate cand(std::uint32_t id, double range_rate, double speed, double off_axis = 0.1) {
  LandingCandidate c;
  c.id = id;
  c.motion_known = true;
  c.range_rate_mps = range_rate;
  c.speed_mps = speed;
  c.off_axis_rad = off_axis;
  return c;
}
LandingCandidate unknown(std::uint32_t id) {
  LandingCandidate c;
  c.id = id;
  return c;
}
}  // namespace

TEST(LandingSelector, GivenRatesWhenClassifiedThenTheDocumentedClasses) {
  const LandingSelector s(LandingParams{});  // descent 0.15 m/s, hover 0.2 m/s
  EXPECT_EQ(s.classify(cand(1, -0.5, 0.5)), MotionClass::kDescending);
  EXPECT_EQ(s.classify(cand(1, 0.3, 0.3)), MotionClass::kMoving);  // climbing
  EXPECT_EQ(s.classify(cand(1, 0.0, 0.5)), MotionClass::kMoving);  // lateral
  EXPECT_EQ(s.classify(cand(1, -0.1, 0.15)), MotionClass::kHovering);
  EXPECT_EQ(s.classify(unknown(1)), MotionClass::kUnknown);
}

TEST(LandingSelector, GivenADescendingAndAHoveringDroneWhenChosenThenTheDescendingOne) {
  LandingSelector s(LandingParams{});
  const std::vector<LandingCandidate> c = {cand(7, 0.0, 0.05, 0.0), cand(9, -0.5, 0.5, 0.4)};
  EXPECT_EQ(s.select(c), 9u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(s.select(c), 9u);
}

TEST(LandingSelector, GivenOneDroneOfUnknownMotionWhenChosenThenItIsTheLandingOne) {
  LandingSelector s(LandingParams{});
  const std::vector<LandingCandidate> c = {unknown(3)};
  EXPECT_EQ(s.select(c), 3u);
}

TEST(LandingSelector, GivenSeveralDronesWithUnknownMotionWhenChosenThenNoneUntilKnown) {
  LandingSelector s(LandingParams{});
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{unknown(1), cand(2, 0.0, 0.0)}), std::nullopt);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, -0.4, 0.4), cand(2, 0.0, 0.0)}), 1u);
}

TEST(LandingSelector, GivenAHoveringChoiceWhenAnotherStartsDescendingThenSwitchAfterSwitchSlices) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  // Both hovering: the one nearer the optical axis.
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, 0, 0, 0.05), cand(2, 0, 0, 0.3)}), 1u);
  const std::vector<LandingCandidate> later = {cand(1, 0, 0, 0.05), cand(2, -0.5, 0.5, 0.3)};
  for (int i = 1; i < 10; ++i) EXPECT_EQ(s.select(later), 1u) << i;
  EXPECT_EQ(s.select(later), 2u);
  // Once chosen, a hovering drone never takes over from a descending one.
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, 0, 0, 0.0), cand(2, -0.5, 0.5, 0.3)}),
              2u);
  }
}

TEST(LandingSelector, GivenAChallengerThatDoesNotWinLongEnoughWhenChosenThenNoSwitch) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  const std::vector<LandingCandidate> calm = {cand(1, 0, 0, 0.05), cand(2, 0, 0, 0.3)};
  const std::vector<LandingCandidate> gust = {cand(1, 0, 0, 0.05), cand(2, 0, 0.5, 0.3)};
  EXPECT_EQ(s.select(calm), 1u);
  for (int round = 0; round < 5; ++round) {
    for (int i = 0; i < 9; ++i) EXPECT_EQ(s.select(gust), 1u);
    EXPECT_EQ(s.select(calm), 1u);  // the streak is broken
  }
}

TEST(LandingSelector, GivenTheLandingDroneGoneWhenChosenThenTheBestRemainingAtOnce) {
  LandingSelector s(LandingParams{});
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, -0.5, 0.5), cand(2, 0, 0)}), 1u);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(2, 0, 0)}), 2u);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{}), std::nullopt);
}
