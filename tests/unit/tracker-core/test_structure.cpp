// GIVEN synthetic rotor discs (events generated here, head-on and tilted, in symmetric and
// asymmetric layouts) WHEN the structure extraction fits ellipses and scores their symmetry THEN
// a head-on disc gives a circle of the disc's diameter, a disc tilted by a gives minor/major =
// cos a, quad-X and hexacopter layouts score high and an asymmetric layout low.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/tracker/sae_filter.hpp"
#include "mmeloc/tracker/structure.hpp"
#include "synthetic.hpp"

using mmeloc::tracker::Box;
using mmeloc::tracker::EventFilterResult;
using mmeloc::tracker::MicroMotionHistogram;
using mmeloc::tracker::MicroMotionParams;
using mmeloc::tracker::RotorEllipse;
using mmeloc::tracker::SaeFilter;
using mmeloc::tracker::SaeParams;
using mmeloc::tracker::score_symmetry;
using mmeloc::tracker::StructureExtractor;
using mmeloc::tracker::StructureParams;
using mmeloc::tracker::StructureResult;
namespace test = mmeloc::tracker::test;

namespace {
constexpr int kW = 1280, kH = 720;

// Generates 20 ms of `events`, SAE-filters them into a histogram and extracts the structure.
StructureResult extract(std::vector<test::Event> ev, const Box& box,
                        const StructureParams& sp = StructureParams{}) {
  test::sort_by_time(ev);
  SaeFilter sae(SaeParams{}, kW, kH);
  MicroMotionHistogram h(MicroMotionParams{}, kW, kH);
  for (const auto& e : ev) {
    if (sae.process(e.t_us, e.x, e.y, e.p) == EventFilterResult::kKept) {
      h.add(e.t_us, e.x, e.y, e.p);
    }
  }
  h.advance(20000);
  StructureExtractor x(sp);
  return x.extract(box, h, sae, 20000);
}

RotorEllipse ellipse_at(double x, double y, double major = 40.0, double minor = 40.0) {
  RotorEllipse e;
  e.centre = {x, y};
  e.major_px = major;
  e.minor_px = minor;
  e.events = 100;
  return e;
}

Box box_around(const test::DroneSprite& s) {
  double x0 = 1e9, x1 = -1e9, y0 = 1e9, y1 = -1e9;
  for (const auto& h : s.hubs) {
    x0 = std::min(x0, s.cx + h.x() - s.radius_px);
    x1 = std::max(x1, s.cx + h.x() + s.radius_px);
    y0 = std::min(y0, s.cy + h.y() - s.radius_px);
    y1 = std::max(y1, s.cy + h.y() + s.radius_px);
  }
  return {x0 - 0.5, y0 - 0.5, x1 - x0 + 1.0, y1 - y0 + 1.0};
}
}  // namespace

TEST(Structure, GivenAHeadOnPropellerDiscWhenFittedThenACircleOfTheDiscDiameter) {
  test::Disc d;
  d.cx = 400.0;
  d.cy = 300.0;
  d.radius_px = 30.0;
  std::vector<test::Event> ev;
  test::emit_disc(d, 0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, Box::from_centre(400, 300, 70, 70));
  ASSERT_EQ(r.ellipses.size(), 1u);
  const RotorEllipse& e = r.ellipses[0];
  EXPECT_NEAR(e.centre.x(), 400.0, 1.0);
  EXPECT_NEAR(e.centre.y(), 300.0, 1.0);
  EXPECT_NEAR(e.major_px, 60.0, 2.0);  // 2 R
  EXPECT_NEAR(e.minor_px, 60.0, 2.0);
  EXPECT_GT(e.minor_px / e.major_px, 0.95);
}

TEST(Structure, GivenADiscWithAQuietHubWhenFittedThenTheOuterRimNotTheHub) {
  // The motor hub (radius 10 px) is static: no events there. Its rim must not pull the fit in.
  test::Disc d;
  d.cx = 400.0;
  d.cy = 300.0;
  d.radius_px = 30.0;
  std::vector<test::Event> ev;
  test::emit_disc(d, 0, 20000, kW, kH, ev);
  std::erase_if(ev,
                [&](const test::Event& e) { return std::hypot(e.x - d.cx, e.y - d.cy) < 10.0; });
  const StructureResult r = extract(ev, Box::from_centre(400, 300, 70, 70));
  ASSERT_EQ(r.ellipses.size(), 1u);
  EXPECT_NEAR(r.ellipses[0].major_px, 60.0, 2.0);
  EXPECT_NEAR(r.ellipses[0].minor_px, 60.0, 2.0);
}

TEST(Structure, GivenADiscTiltedBy50DegWhenFittedThenMinorOverMajorIsCosOfTheTilt) {
  test::Disc d;
  d.cx = 400.0;
  d.cy = 300.0;
  d.radius_px = 40.0;
  d.tilt_rad = 50.0 * std::numbers::pi / 180.0;
  std::vector<test::Event> ev;
  test::emit_disc(d, 0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, Box::from_centre(400, 300, 90, 60));
  ASSERT_EQ(r.ellipses.size(), 1u);
  const RotorEllipse& e = r.ellipses[0];
  EXPECT_NEAR(e.major_px, 80.0, 2.5);
  EXPECT_NEAR(e.minor_px / e.major_px, std::cos(d.tilt_rad), 0.04);  // 0.643
  // Tilt about the image x axis squeezes the rows: the major axis lies along x.
  EXPECT_TRUE(e.angle_deg < 5.0 || e.angle_deg > 175.0) << e.angle_deg;
}

TEST(Structure, GivenFourRotorDiscsSymmetricAboutTheCentreWhenScoredThenHighForFourRotors) {
  const auto quad = test::DroneSprite::quad(640, 360, 60, 50, 25);
  std::vector<test::Event> ev;
  quad.emit(0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, box_around(quad));
  ASSERT_EQ(r.ellipses.size(), 4u);
  EXPECT_GT(r.symmetry.score, 0.8);
  EXPECT_EQ(r.symmetry.rotor_count, 4);
  for (const auto& e : r.ellipses) EXPECT_NEAR(e.major_px, 50.0, 2.5);
}

TEST(Structure, GivenRotorPairsMergedSideBySideThenEachClusterIsCentredOnItsPairsMidpoint) {
  // GIVEN a quad-X whose left and right discs are 4 px apart (hubs 22 px off the centre line,
  // radius 20 px), closer than a 5 px micro-motion bin: each pair is one bin cluster but two
  // pixel blobs, and the outline's longest chain, hence the fit, is one of its discs (as for a
  // Mini 3 Pro in bright light, whose discs' events reach the full blade span)
  const auto quad = test::DroneSprite::quad(640, 360, 22, 48, 20);
  std::vector<test::Event> ev;
  quad.emit(0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, box_around(quad));
  // THEN two clusters, centred on the pairs' midpoints (640, 360 -+ 48), which mirror each other
  // through the box centre: a point-symmetric layout for the symmetry test
  ASSERT_EQ(r.ellipses.size(), 2u);
  for (const RotorEllipse& e : r.ellipses) {
    EXPECT_NEAR(e.centre.x(), 640.0, 2.0);
    EXPECT_NEAR(std::abs(e.centre.y() - 360.0), 48.0, 2.0);
  }
  EXPECT_GT(r.symmetry.score, mmeloc::tracker::ClassifierParams{}.symmetry_min);
}

TEST(Structure, GivenADroneCutByTheImageTopThenItsVisibleRotorsAreSymmetricAlongTheBorder) {
  // GIVEN a quad-X above the image's top row: its far rotors out of view, the near ones' hubs
  // 2 px above the border (radius 17 px: 15 px of each disc in view), and a box from the border
  // to 6 px below them (the Kalman box of a drone moving out of view lags its shrinking part)
  const auto quad = test::DroneSprite::quad(640, -32, 21, 30, 17);
  std::vector<test::Event> ev;
  quad.emit(0, 20000, kW, kH, ev);
  std::erase_if(ev, [](const test::Event& e) { return e.y < 0 || e.y >= kH; });
  const Box cut{640.0 - 38.5, 0.0, 77.0, 21.5};
  const StructureResult r = extract(ev, cut);
  // THEN two clusters, mirror images along the border (x) about the box centre, but both
  // towards the border from the box centre's row (a cut disc's events crowd at the cut): as
  // points they are no mirrors, and only the uncut axis is tested
  ASSERT_EQ(r.ellipses.size(), 2u);
  EXPECT_NEAR(std::abs(r.ellipses[0].centre.x() - 640.0), 21.0, 3.0);
  EXPECT_NEAR(r.ellipses[0].centre.x() + r.ellipses[1].centre.x(), 2.0 * 640.0, 3.0);
  for (const RotorEllipse& e : r.ellipses) EXPECT_LT(e.centre.y(), cut.cy() - 1.0);
  EXPECT_LT(score_symmetry(r.ellipses, cut.centre(), StructureParams{}).score,
            mmeloc::tracker::ClassifierParams{}.symmetry_min);
  EXPECT_GT(r.symmetry.score, mmeloc::tracker::ClassifierParams{}.symmetry_min);
  EXPECT_EQ(r.symmetry.rotor_count, 2);
}

TEST(Structure, GivenSixRotorDiscsOnACircleWhenScoredThenHighForSixRotors) {
  const auto hex = test::DroneSprite::hex(640, 360, 80, 25);
  std::vector<test::Event> ev;
  hex.emit(0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, box_around(hex));
  ASSERT_EQ(r.ellipses.size(), 6u);
  EXPECT_GT(r.symmetry.score, 0.8);
  EXPECT_EQ(r.symmetry.rotor_count, 6);
}

TEST(Structure, GivenEightRotorDiscsOnACircleWhenScoredThenHighForEightRotors) {
  // An octocopter (S1000-like): hubs at 22.5 + 45 k deg, discs 76 px apart at the hubs' 100 px
  test::DroneSprite octo;
  octo.cx = 640;
  octo.cy = 360;
  octo.radius_px = 25;
  for (int k = 0; k < 8; ++k) {
    const double a = (22.5 + 45.0 * k) * std::numbers::pi / 180.0;
    octo.hubs.emplace_back(100.0 * std::cos(a), 100.0 * std::sin(a));
  }
  std::vector<test::Event> ev;
  octo.emit(0, 20000, kW, kH, ev);
  StructureParams sp;
  sp.rotor_counts = {4, 6, 8};
  const StructureResult r = extract(ev, box_around(octo), sp);
  ASSERT_EQ(r.ellipses.size(), 8u);
  EXPECT_GT(r.symmetry.score, 0.8);
  EXPECT_EQ(r.symmetry.rotor_count, 8);
}

TEST(Structure, GivenFourDiscsInAnAsymmetricLayoutWhenScoredThenLow) {
  test::DroneSprite s;
  s.cx = 640;
  s.cy = 360;
  s.radius_px = 25;
  s.hubs = {{-70, -50}, {10, -50}, {-70, 50}, {70, 20}};
  std::vector<test::Event> ev;
  s.emit(0, 20000, kW, kH, ev);
  const StructureResult r = extract(ev, box_around(s));
  ASSERT_EQ(r.ellipses.size(), 4u);
  EXPECT_LT(r.symmetry.score, 0.2);
}

TEST(Structure, GivenHandMadeEllipsesWhenScoredThenTheFormulaValues) {
  const StructureParams p;
  const Eigen::Vector2d c(100, 100);
  const RotorEllipse quad[] = {ellipse_at(150, 140), ellipse_at(50, 140), ellipse_at(150, 60),
                               ellipse_at(50, 60)};
  auto s = score_symmetry(quad, c, p);
  EXPECT_NEAR(s.score, 1.0, 1e-12);  // perfect mirrors, equal hub distances, four of four
  EXPECT_EQ(s.rotor_count, 4);
  // Half the axes on one ellipse: its pairs score 0.5 x 0.5 = 0.25 in axis similarity.
  RotorEllipse uneven[] = {quad[0], quad[1], quad[2], quad[3]};
  uneven[3].major_px = 20.0;
  uneven[3].minor_px = 20.0;
  s = score_symmetry(uneven, c, p);
  EXPECT_NEAR(s.score, (1.0 + 1.0 + 0.25 + 0.25) / 4.0, 1e-12);
  // Two mirrored halves (discs merged side by side): 2/4 of a quad, or a merged pair.
  const RotorEllipse halves[] = {ellipse_at(150, 100, 80, 40), ellipse_at(50, 100, 80, 40)};
  s = score_symmetry(halves, c, p);
  EXPECT_NEAR(s.score, 1.0, 1e-12);
  EXPECT_EQ(s.rotor_count, 2);
  StructureParams strict = p;
  strict.accept_merged_pairs = false;
  EXPECT_NEAR(score_symmetry(halves, c, strict).score, 0.5, 1e-12);
  // A single cluster, or none, has no symmetry.
  EXPECT_EQ(score_symmetry(std::span(quad).first(1), c, p).score, 0.0);
  EXPECT_EQ(score_symmetry({}, c, p).score, 0.0);
}

// GIVEN the two visible discs of a half-hidden quad, mirrored about the box centre, with two
//       small fragments beside them (a disc split by the occluder's edge)
// WHEN scored  THEN the two largest clusters score as a pair (1.0, two rotors) whatever else was
//      found; without accept_merged_pairs only as a quad whose fragments mirror nothing (0.66,
//      the figure before the two largest were scored as a pair whenever more were found)
TEST(Structure, GivenTwoMirroredDiscsWithFragmentsWhenScoredThenTheTwoLargestScoreAsAPair) {
  const StructureParams p;
  const Eigen::Vector2d c(100, 100);
  RotorEllipse found[] = {ellipse_at(100, 40), ellipse_at(100, 160), ellipse_at(130, 60, 8, 6),
                          ellipse_at(75, 150, 10, 6)};
  found[2].events = 12;
  found[3].events = 9;
  const auto s = score_symmetry(found, c, p);
  EXPECT_NEAR(s.score, 1.0, 1e-12);
  EXPECT_EQ(s.rotor_count, 2);
  StructureParams strict = p;
  strict.accept_merged_pairs = false;
  EXPECT_LT(score_symmetry(found, c, strict).score, 0.8);
}

TEST(Structure, GivenMirroredClustersOffTheBoxCentreWhenScoredThenTheMirrorErrorCounts) {
  const StructureParams p;  // mirror_sigma 0.25
  // Pairs mirrored about (100, 100) but scored about (110, 100): every mirror misses by 20 px,
  // and the hub distances become 56.6 and 72.1 px.
  const RotorEllipse quad[] = {ellipse_at(150, 140), ellipse_at(50, 140), ellipse_at(150, 60),
                               ellipse_at(50, 60)};
  const auto s = score_symmetry(quad, Eigen::Vector2d(110, 100), p);
  const double r1 = std::hypot(40.0, 40.0), r2 = std::hypot(60.0, 40.0);
  const double rbar = 0.5 * (r1 + r2);
  const double pair = std::exp(-std::pow(20.0 / (0.25 * rbar), 2));
  const double cv = 0.5 * (r2 - r1) / rbar;
  EXPECT_NEAR(s.score, pair * std::exp(-std::pow(cv / 0.25, 2)), 1e-9);
}
