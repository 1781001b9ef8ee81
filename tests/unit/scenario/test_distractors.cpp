// GIVEN a scenario with distractors WHEN the world is queried THEN balls fly ballistic paths,
// launches are seeded and reproducible, and every distractor has a stable id and its kind's data.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/scenario/distractors.hpp"
#include "mmeloc/scenario/world.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

constexpr double kG = 9.80665;

const char* kListedBall =
    "distractors:\n"
    "  - kind: tennis_ball\n"
    "    launch_times_s: [1.0, 4.0]\n"
    "    from_m: [-2.5, 0.8, 1.5]\n"
    "    to_m: [2.5, -0.8, 1.5]\n"
    "    flight_time_s: 1.4\n"
    "    position_spread_m: 0.0\n"
    "    flight_time_spread_s: 0.0\n";

const DistractorState* find(const std::vector<DistractorState>& all, int id) {
  for (const auto& d : all) {
    if (d.id == id) return &d;
  }
  return nullptr;
}

TEST(ScenarioDistractors, GivenListedThrowWhenQueriedThenPositionIsP0PlusV0TPlusHalfGT2) {
  const World w(test::load_edited({{"distractors: []\n", kListedBall}}), 5);
  ASSERT_EQ(w.ball_throws().size(), 2u);
  // Symmetric throw between equal heights: v0 = ((to - from) / T, v0_z = g T / 2).
  const double T = 1.4;
  const Eigen::Vector3d p0(-2.5, 0.8, 1.5);
  const Eigen::Vector3d v0(5.0 / T, -1.6 / T, 0.5 * kG * T);
  const BallThrow& b = w.ball_throws()[1];
  EXPECT_EQ(b.id, 1001);
  EXPECT_DOUBLE_EQ(b.launch_time_s, 4.0);
  EXPECT_LT((b.v0_W - v0).norm(), 1e-12);
  for (double tau : {0.0, 0.1, 0.35, 0.7, 1.1, 1.39}) {
    const auto all = w.distractors(4.0 + tau);
    const DistractorState* d = find(all, 1001);
    ASSERT_NE(d, nullptr);
    EXPECT_TRUE(d->active) << tau;
    const Eigen::Vector3d expected =
        p0 + v0 * tau + 0.5 * Eigen::Vector3d(0.0, 0.0, -kG) * tau * tau;
    EXPECT_LT((d->p_W - expected).norm(), 1e-12) << tau;
    EXPECT_LT((d->v_W - (v0 + Eigen::Vector3d(0.0, 0.0, -kG * tau))).norm(), 1e-12) << tau;
    EXPECT_EQ(d->kind, DistractorKind::kTennisBall);
    EXPECT_DOUBLE_EQ(d->size_m, 0.067);
  }
  // Apex at T / 2, g T^2 / 8 above the hand; caught at the catch point.
  EXPECT_NEAR(find(w.distractors(4.7), 1001)->p_W.z(), 1.5 + kG * T * T / 8.0, 1e-12);
  EXPECT_LT((find(w.distractors(5.4), 1001)->p_W - Eigen::Vector3d(2.5, -0.8, 1.5)).norm(), 1e-12);
  // Outside its flight the ball is inactive and still.
  const DistractorState* before = find(w.distractors(3.9), 1001);
  EXPECT_FALSE(before->active);
  EXPECT_EQ(before->v_W.norm(), 0.0);
  EXPECT_FALSE(find(w.distractors(5.5), 1001)->active);
  EXPECT_TRUE(find(w.distractors(1.5), 1000)->active);
}

TEST(ScenarioDistractors, GivenRateWhenDrawnForManySeedsThenMeanCountIsRateTimesWindow) {
  BallSourceConfig src;
  src.rate_hz = 0.4;
  src.first_launch_s = 1.0;
  src.last_launch_s = 22.0;
  src.from_m = {-2.5, 0.8, 1.5};
  src.to_m = {2.5, -0.8, 1.5};
  src.flight_time_s = 1.4;
  double total = 0.0;
  const int seeds = 400;
  for (int s = 0; s < seeds; ++s) {
    const auto throws = draw_ball_throws(src, 0, static_cast<std::uint64_t>(s));
    total += static_cast<double>(throws.size());
    for (std::size_t k = 0; k < throws.size(); ++k) {
      EXPECT_GE(throws[k].launch_time_s, 1.0);
      EXPECT_LE(throws[k].launch_time_s, 22.0);
      if (k > 0) {
        EXPECT_GE(throws[k].launch_time_s, throws[k - 1].launch_time_s);
      }
    }
  }
  // Poisson: mean 0.4 * 21 = 8.4, standard error sqrt(8.4 / 400) = 0.145.
  EXPECT_NEAR(total / seeds, 8.4, 4.0 * std::sqrt(8.4 / seeds));
}

TEST(ScenarioDistractors, GivenSameSeedWhenDrawnTwiceThenLaunchesAreIdenticalAndDifferOtherwise) {
  const ScenarioConfig c = load_scenario(test::scenario_path("background_severe"));
  const World a(c, 42), b(c, 42), other(c, 43);
  ASSERT_FALSE(a.ball_throws().empty());
  ASSERT_EQ(a.ball_throws().size(), b.ball_throws().size());
  for (std::size_t i = 0; i < a.ball_throws().size(); ++i) {
    EXPECT_EQ(a.ball_throws()[i].id, b.ball_throws()[i].id);
    EXPECT_EQ(a.ball_throws()[i].launch_time_s, b.ball_throws()[i].launch_time_s);
    EXPECT_EQ(a.ball_throws()[i].p0_W, b.ball_throws()[i].p0_W);
    EXPECT_EQ(a.ball_throws()[i].v0_W, b.ball_throws()[i].v0_W);
  }
  bool differs = a.ball_throws().size() != other.ball_throws().size();
  for (std::size_t i = 0; !differs && i < a.ball_throws().size(); ++i) {
    differs = a.ball_throws()[i].launch_time_s != other.ball_throws()[i].launch_time_s;
  }
  EXPECT_TRUE(differs);
}

TEST(ScenarioDistractors, GivenSeveralSourcesWhenListedThenIdsAndKindsFollowTheEntryOrder) {
  const World w(load_scenario(test::scenario_path("background_severe")), 9);
  int tennis = 0, football = 0;
  int last_id = -1;
  for (const auto& d : w.distractors(10.0)) {
    EXPECT_GT(d.id, last_id);
    last_id = d.id;
    if (d.kind == DistractorKind::kTennisBall) {
      EXPECT_EQ(d.id, 1000 + tennis++);
    } else {
      EXPECT_EQ(d.kind, DistractorKind::kFootball);
      EXPECT_EQ(d.id, 2000 + football++);
      EXPECT_DOUBLE_EQ(d.size_m, 0.20);
    }
  }
  EXPECT_GT(tennis, 5);
  EXPECT_GT(football, 5);
}

TEST(ScenarioDistractors, GivenBirdLightAndShadowWhenQueriedThenKindDataFollowTheirModels) {
  const World w(load_scenario(test::scenario_path("distractors_all")), 1);
  // Bird (entry 1): start (-4, 1.5, 4.3), v (1.6, -0.3, 0), active 3-8 s, 9 Hz, 3 cm bob.
  const double tau = 1.25;
  const auto all = w.distractors(3.0 + tau);
  const DistractorState* bird = find(all, 2000);
  ASSERT_NE(bird, nullptr);
  EXPECT_EQ(bird->kind, DistractorKind::kBird);
  EXPECT_TRUE(bird->active);
  const double phase = 2.0 * std::numbers::pi * 9.0 * tau;
  EXPECT_LT(
      (bird->p_W - Eigen::Vector3d(-4.0 + 1.6 * tau, 1.5 - 0.3 * tau, 4.3 + 0.03 * std::sin(phase)))
          .norm(),
      1e-12);
  EXPECT_NEAR(std::get<BirdDetail>(bird->detail).wing_phase_rad, phase, 1e-12);
  EXPECT_FALSE(find(w.distractors(9.0), 2000)->active);

  // Light (entry 2): 2 Hz, duty 0.5: on during the first quarter second of each half second.
  EXPECT_TRUE(std::get<LightDetail>(find(w.distractors(0.1), 3000)->detail).on);
  EXPECT_FALSE(std::get<LightDetail>(find(w.distractors(0.3), 3000)->detail).on);
  EXPECT_TRUE(std::get<LightDetail>(find(w.distractors(10.05), 3000)->detail).on);

  // Shadow (entry 3): edge from x = -5 at 0.8 m/s from t = 10 s, on the ceiling at 6 m.
  const DistractorState* shadow = find(w.distractors(12.5), 4000);
  ASSERT_NE(shadow, nullptr);
  EXPECT_TRUE(shadow->active);
  EXPECT_LT((shadow->p_W - Eigen::Vector3d(-5.0 + 0.8 * 2.5, 0.0, 6.0)).norm(), 1e-12);
  const auto& sd = std::get<ShadowDetail>(shadow->detail);
  EXPECT_LT((sd.shadow_side_W - Eigen::Vector3d(-1.0, 0.0, 0.0)).norm(), 1e-15);
  EXPECT_NEAR(std::abs(sd.edge_direction_W.dot(Eigen::Vector3d::UnitX())), 0.0, 1e-15);
}

TEST(ScenarioDistractors, GivenOtherDroneWhenQueriedThenItHoversWithItsOwnRotorsAndId) {
  const World w(load_scenario(test::scenario_path("multi_drone")), 2);
  const auto others = w.other_drones(4.1 / 4.0);
  ASSERT_EQ(others.size(), 1u);
  EXPECT_EQ(others[0].id, 1000);
  // Sway quarter period on x: x = 2.5 + 0.05.
  EXPECT_NEAR(others[0].p_W.x(), 2.55, 1e-12);
  EXPECT_EQ(others[0].rotors.size(), 4u);
  EXPECT_NEAR(
      std::atan2(others[0].q_WD.toRotationMatrix()(1, 0), others[0].q_WD.toRotationMatrix()(0, 0)),
      0.5, 1e-12);
  const auto all = w.distractors(4.1 / 4.0);
  ASSERT_EQ(all.size(), 1u);
  EXPECT_EQ(all[0].kind, DistractorKind::kDrone);
  EXPECT_LT((all[0].p_W - others[0].p_W).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(all[0].size_m, 0.32);
  EXPECT_EQ(w.other_drone_models()[0].name, "dji_mavic_2");
}

TEST(ScenarioDistractors, GivenOcclusionWhenDroneIsLevelThenTheConfiguredShareOfItsLengthIsHidden) {
  // Hover, yaw 0, no sway: level drone; 25 % of the 0.25 m length hidden on +x.
  const ScenarioConfig c = test::load_edited(
      {{"fraction: 0.0", "fraction: 0.25"},
       {"  kind: zigzag\n  speed: medium             # slow | medium | rapid, or mean_speed_mps\n",
        "  kind: hover\n"},
       {"  center_m: [0.0, 0.0]      # [m] area centre over the pad (x, y in W)\n"
        "  area_m: [3.0, 2.0]        # [m] extent along x (legs) and y (sweep)\n"
        "  altitude_m: [3.0, 4.0]    # [m] band\n"
        "  altitude_period_s: 12.0   # [s]\n"
        "  legs_per_sweep: 6\n"
        "  turn_overshoot_m: 0.4     # [m] distance a leg reversal travels beyond the straight "
        "leg\n",
        "  position_m: [0.3, 0.2, 3.5]\n"}});
  const World w(c, 1);
  const Occluder o = w.occluder(2.0);
  EXPECT_TRUE(o.active);
  EXPECT_NEAR(o.boundary_m, 0.3 + 0.125 - 0.0625, 1e-12);
  EXPECT_TRUE(o.hides({0.3 + 0.07, 0.2, 3.5}));
  EXPECT_FALSE(o.hides({0.3 + 0.05, 0.2, 3.5}));
  // Default: no occlusion.
  EXPECT_FALSE(World(load_scenario(test::scenario_path("indoor_default")), 1).occluder(2.0).active);
}

TEST(ScenarioDistractors, GivenShippedBallCasesWhenThrownForManySeedsThenBallsStayUnderTheMesh) {
  for (const char* name : {"background_light", "background_severe", "distractors_all"}) {
    const ScenarioConfig c = load_scenario(test::scenario_path(name));
    const double limit = c.scene.overhead_limit_m();
    for (std::uint64_t seed = 1; seed <= 20; ++seed) {
      const World w(c, seed);
      for (const BallThrow& b : w.ball_throws()) {
        // Apex of p0_z + v0_z tau - g tau^2 / 2: p0_z + v0_z^2 / 2g (v0_z > 0).
        const double apex = b.p0_W.z() + 0.5 * std::max(0.0, b.v0_W.z()) * b.v0_W.z() / kG;
        EXPECT_LT(apex + 0.1, limit) << name << " seed " << seed << " id " << b.id;
      }
    }
  }
}

}  // namespace
}  // namespace mmeloc::scenario
