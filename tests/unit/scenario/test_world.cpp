// GIVEN a scenario and a seed WHEN the world is built THEN its queries are deterministic and
// consistent with each other (state, ground truth, rotors, time conversions).
#include <gtest/gtest.h>

#include "mmeloc/scenario/attitude.hpp"
#include "mmeloc/scenario/random.hpp"
#include "mmeloc/scenario/time.hpp"
#include "mmeloc/scenario/world.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

TEST(ScenarioWorld, GivenSameSeedWhenBuiltTwiceThenEveryQueryIsIdentical) {
  const ScenarioConfig c = load_scenario(test::scenario_path("distractors_all"));
  const World a(c, 1234), b(c, 1234), other(c, 4321);
  for (double t : {0.0, 3.3, 11.7}) {
    const DroneState sa = a.drone(t), sb = b.drone(t);
    EXPECT_EQ(sa.p_W, sb.p_W);
    EXPECT_EQ(sa.q_WD.coeffs(), sb.q_WD.coeffs());
    for (std::size_t i = 0; i < sa.rotors.size(); ++i) {
      EXPECT_EQ(sa.rotors[i].phase_rad, sb.rotors[i].phase_rad);
    }
    const auto da = a.distractors(t), db = b.distractors(t);
    ASSERT_EQ(da.size(), db.size());
    for (std::size_t i = 0; i < da.size(); ++i) {
      EXPECT_EQ(da[i].id, db[i].id);
      EXPECT_EQ(da[i].p_W, db[i].p_W);
    }
  }
  // Another seed: the same trajectory, other rotor phases.
  EXPECT_EQ(a.drone(2.0).p_W, other.drone(2.0).p_W);
  EXPECT_NE(a.drone_model().rotors[0].phase_offset_rad,
            other.drone_model().rotors[0].phase_offset_rad);
  EXPECT_EQ(World(c).seed(), c.seed);
}

TEST(ScenarioWorld, GivenDroneStateWhenQueriedThenThrustAndGroundTruthAreConsistent) {
  const World w(load_scenario(test::scenario_path("indoor_default")), 1);
  const double t = 7.25;
  const DroneState s = w.drone(t);
  const PathSample p = w.trajectory().path(t);
  EXPECT_EQ(s.p_W, p.p_W);
  EXPECT_EQ(s.v_W, p.v_W);
  EXPECT_NEAR(s.thrust_N, 0.249 * (p.a_W - gravity_W()).norm(), 1e-12);
  EXPECT_LT((s.q_WD * Eigen::Vector3d::UnitZ() - (p.a_W - gravity_W()).normalized()).norm(), 1e-12);
  EXPECT_NEAR(s.q_WD.norm(), 1.0, 1e-15);
  const GroundTruth g = w.ground_truth(t);
  EXPECT_EQ(g.stamp_ns, 7'250'000'000);
  EXPECT_EQ(g.p_W, s.p_W);
  EXPECT_EQ(g.v_W, s.v_W);
  EXPECT_EQ(g.q_WD.coeffs(), s.q_WD.coeffs());
  EXPECT_EQ(w.drone_at_ns(7'250'000'000).p_W, s.p_W);
}

TEST(ScenarioWorld, GivenTimeHelpersWhenConvertingThenNanosecondsRoundTrip) {
  EXPECT_EQ(to_nanoseconds(1.5), 1'500'000'000);
  EXPECT_EQ(to_nanoseconds(2.5e-9), 3);  // rounds to nearest (half away from zero)
  EXPECT_DOUBLE_EQ(to_seconds(2'500'000), 0.0025);
  for (std::int64_t ns : {0LL, 1LL, 123'456'789LL, 599'999'999'999LL}) {
    EXPECT_EQ(to_nanoseconds(to_seconds(ns)), ns);
  }
}

TEST(ScenarioWorld, GivenPurposeSaltsWhenStreamsAreMadeThenTheyAreDistinctAndReproducible) {
  auto a = make_rng(1, "imu"), b = make_rng(1, "imu"), c = make_rng(1, "balls.0");
  auto d = make_rng(2, "imu");
  const auto va = a(), vb = b(), vc = c(), vd = d();
  EXPECT_EQ(va, vb);
  EXPECT_NE(va, vc);
  EXPECT_NE(va, vd);
  EXPECT_NE(salt_of("imu"), salt_of("imu2"));
}

TEST(ScenarioWorld, GivenSceneWhenQueriedThenIndoorHasRoomAndMeshAndOutdoorOnlyGround) {
  const World in(load_scenario(test::scenario_path("indoor_default")), 1);
  EXPECT_DOUBLE_EQ(in.scene().overhead_limit_m(), 5.0);
  const Plane* wall = in.scene().find_plane("wall_+x");
  ASSERT_NE(wall, nullptr);
  EXPECT_EQ(wall->point_W, Eigen::Vector3d(5.0, 0.0, 3.0));
  EXPECT_EQ(wall->normal_W, Eigen::Vector3d(-1.0, 0.0, 0.0));
  const World out(load_scenario(test::scenario_path("outdoor_default")), 1);
  EXPECT_EQ(out.scene().planes.size(), 1u);
  EXPECT_TRUE(std::isinf(out.scene().overhead_limit_m()));
}

}  // namespace
}  // namespace mmeloc::scenario
