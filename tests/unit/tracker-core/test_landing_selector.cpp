// GIVEN drone candidates with hand-set motion WHEN the landing drone is chosen THEN descending
// beats moving beats hovering, a rate within two standard errors of its threshold does not make a
// class, the choice is kept against challengers for switch_slices, a single drone is the landing
// one at once, several wait until their motion is known, and a lost landing drone is handed to a
// newly found track at once but to a drone tracked beside it only after switch_slices.
#include <gtest/gtest.h>

#include <limits>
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

namespace {
// Two hovering drones, then drone 2 descends: it takes over after switch_slices (10).
void switch_to_the_descending_drone(LandingSelector& s) {
  // Both hovering: the one nearer the optical axis.
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, 0, 0, 0.05), cand(2, 0, 0, 0.3)}), 1u);
  const std::vector<LandingCandidate> later = {cand(1, 0, 0, 0.05), cand(2, -0.5, 0.5, 0.3)};
  for (int i = 1; i < 10; ++i) EXPECT_EQ(s.select(later), 1u) << i;
  EXPECT_EQ(s.select(later), 2u);
}
}  // namespace

TEST(LandingSelector, GivenAHoveringChoiceWhenAnotherStartsDescendingThenSwitchAfterSwitchSlices) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  switch_to_the_descending_drone(s);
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

TEST(LandingSelector, GivenRatesWithinTwoStandardErrorsOfTheThresholdsThenNoClassFromNoise) {
  const LandingSelector s(LandingParams{});  // descent 0.15 m/s, hover 0.2 m/s
  LandingCandidate noisy = cand(1, -0.25, 0.25);
  noisy.range_rate_se_mps = 0.1;  // -0.25 + 2 x 0.1 = -0.05: not below -0.15
  noisy.speed_se_mps = 0.1;       // 0.25 - 2 x 0.1 = 0.05: not above 0.2
  EXPECT_EQ(s.classify(noisy), MotionClass::kHovering);
  LandingCandidate descending = cand(1, -0.5, 0.5);
  descending.range_rate_se_mps = 0.1;  // -0.5 + 0.2 = -0.3 < -0.15
  descending.speed_se_mps = 0.1;
  EXPECT_EQ(s.classify(descending), MotionClass::kDescending);
  LandingCandidate lateral = cand(1, 0.0, 0.6);
  lateral.range_rate_se_mps = 0.1;
  lateral.speed_se_mps = 0.1;  // 0.6 - 0.2 = 0.4 > 0.2
  EXPECT_EQ(s.classify(lateral), MotionClass::kMoving);
}

TEST(LandingSelector, GivenARateWithoutAFiniteErrorThenNoClassFromIt) {
  const LandingSelector s(LandingParams{});
  LandingCandidate two_samples = cand(1, -0.8, 0.8);
  two_samples.range_rate_se_mps = std::numeric_limits<double>::infinity();
  two_samples.speed_se_mps = std::numeric_limits<double>::infinity();
  EXPECT_EQ(s.classify(two_samples), MotionClass::kHovering);
}

TEST(LandingSelector, GivenASwitchWhenTheNewLandingTrackEndsThenTheDemotedDroneIsNotTakenAtOnce) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  switch_to_the_descending_drone(s);  // drone 2 the landing one now, drone 1 beside it
  // Drone 2's track ends at once: drone 1 was tracked beside it, so it must win 10 slices first.
  const std::vector<LandingCandidate> alone = {cand(1, 0, 0, 0.05)};
  for (int i = 1; i < 10; ++i) EXPECT_EQ(s.select(alone), std::nullopt) << i;
  EXPECT_EQ(s.select(alone), 1u);
}

TEST(LandingSelector, GivenTheLandingDroneLostWhenOnlyADroneTrackedBesideItRemainsThenItWaits) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, -0.5, 0.5), cand(2, 0, 0)}), 1u);
  // Track 1 ends (clipped at the border): drone 2 was known not to be the landing one.
  const std::vector<LandingCandidate> alone = {cand(2, 0, 0)};
  for (int i = 1; i < 10; ++i) EXPECT_EQ(s.select(alone), std::nullopt) << i;
  EXPECT_EQ(s.select(alone), 2u);  // still the only drone after switch_slices: the landing one
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{}), std::nullopt);
}

TEST(LandingSelector, GivenTheLandingDroneLostWhenANewTrackAppearsThenTheNewTrackAtOnce) {
  LandingParams p;
  p.switch_slices = 10;
  LandingSelector s(p);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(1, 0, 0.5), cand(2, 0, 0)}), 1u);
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(2, 0, 0)}), std::nullopt);
  // The drone found again under a new track id, hovering for now: it, not the known other one.
  EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(2, 0, 0), cand(5, 0, 0.05, 0.3)}), 5u);
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(s.select(std::vector<LandingCandidate>{cand(2, 0, 0), cand(5, 0, 0.05, 0.3)}), 5u);
  }
}
