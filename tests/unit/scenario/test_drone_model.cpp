// GIVEN the drone catalogue WHEN a model is looked up and realised THEN its geometry is the
// paper's, its rotors fit the footprint, and blade phases follow 2 pi rps t + offset exactly.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/scenario/drone_model.hpp"
#include "mmeloc/scenario/random.hpp"
#include "mmeloc/scenario/world.hpp"
#include "scenario_test_util.hpp"

namespace mmeloc::scenario {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(ScenarioDroneModel, GivenCatalogueWhenListedThenThePapersDronesAndAHexacopterArePresent) {
  const auto names = builtin_drone_names();
  for (const char* n : {"dji_mini_3_pro", "dji_mavic_2", "dji_m30t", "hexacopter",
                        "holybro_x500_v2", "x500_plus", "h_quad_5in", "tarot_680_hex", "dji_s900",
                        "dji_s1000_octo", "coaxial_x8"}) {
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
  }
  EXPECT_FALSE(builtin_drone("dji_phantom_9").has_value());
}

TEST(ScenarioDroneModel, GivenPaperDronesWhenLookedUpThenSizesAreTheOnesWithUnfoldedProps) {
  struct Expect {
    const char* name;
    double l, w, h;
  };
  for (const Expect& e :
       {Expect{"dji_mini_3_pro", 0.25, 0.36, 0.07}, Expect{"dji_mavic_2", 0.32, 0.24, 0.08},
        Expect{"dji_m30t", 0.49, 0.61, 0.22}}) {
    const DroneModel m = *builtin_drone(e.name);
    EXPECT_EQ(m.size_m, Eigen::Vector3d(e.l, e.w, e.h)) << e.name;
    EXPECT_EQ(m.rotors.size(), 4u) << e.name;
  }
  const DroneModel mini = *builtin_drone("dji_mini_3_pro");
  EXPECT_NEAR(mini.rotors[0].radius_m, 0.076, 1e-12);
  EXPECT_EQ(mini.rotors[0].blade_count, 2);
  EXPECT_EQ(builtin_drone("hexacopter")->rotors.size(), 6u);
}

TEST(ScenarioDroneModel, GivenEveryModelWhenLaidOutThenRotorDiscsFitTheFootprintAndSpinsBalance) {
  for (const auto& name : builtin_drone_names()) {
    const DroneModel m = *builtin_drone(name);
    double spin_sum = 0.0;
    for (const Rotor& r : m.rotors) {
      EXPECT_LE(std::abs(r.p_in_D.x()) + r.radius_m, 0.5 * m.size_m.x() + 1e-12) << name;
      EXPECT_LE(std::abs(r.p_in_D.y()) + r.radius_m, 0.5 * m.size_m.y() + 1e-12) << name;
      EXPECT_LE(r.p_in_D.z(), 0.5 * m.size_m.z() + 1e-12) << name;
      EXPECT_GE(r.p_in_D.z(), -0.5 * m.size_m.z() - 1e-12) << name;
      // Hover speeds of docs/airframes.md: 50 rev/s (15 in props, 6 kg) to 216 (5 in, 0.65 kg).
      EXPECT_GE(r.rev_per_s, 50.0) << name;
      EXPECT_LE(r.rev_per_s, 220.0) << name;
      spin_sum += r.spin_sign();
    }
    EXPECT_EQ(spin_sum, 0.0) << name << ": yaw torques must cancel";
    EXPECT_GT(m.rcs_m2, 0.0);
    EXPECT_GE(m.reflectance, 0.0);
    EXPECT_LE(m.reflectance, 1.0);
  }
}

TEST(ScenarioDroneModel, GivenQuadXWhenLaidOutThenHubsAreAtTheCornersMinusARadius) {
  // Mini 3 Pro: (+-(0.125 - 0.076), +-(0.18 - 0.076)); PX4 order FR ccw, RL ccw, FL cw, RR cw.
  const DroneModel m = *builtin_drone("dji_mini_3_pro");
  const double x = 0.125 - 0.076, y = 0.18 - 0.076;
  EXPECT_LT((m.rotors[0].p_in_D.head<2>() - Eigen::Vector2d(x, -y)).norm(), 1e-12);
  EXPECT_LT((m.rotors[1].p_in_D.head<2>() - Eigen::Vector2d(-x, y)).norm(), 1e-12);
  EXPECT_LT((m.rotors[2].p_in_D.head<2>() - Eigen::Vector2d(x, y)).norm(), 1e-12);
  EXPECT_LT((m.rotors[3].p_in_D.head<2>() - Eigen::Vector2d(-x, -y)).norm(), 1e-12);
  EXPECT_EQ(m.rotors[0].spin, SpinDirection::kCounterClockwise);
  EXPECT_EQ(m.rotors[2].spin, SpinDirection::kClockwise);
}

TEST(ScenarioDroneModel, GivenHexacopterWhenLaidOutThenNeighbouringDiscsDoNotOverlap) {
  const DroneModel m = *builtin_drone("hexacopter");
  for (std::size_t i = 0; i < 6; ++i) {
    const Rotor& a = m.rotors[i];
    const Rotor& b = m.rotors[(i + 1) % 6];
    EXPECT_GE((a.p_in_D - b.p_in_D).norm(), a.radius_m + b.radius_m - 1e-12);
    EXPECT_NE(a.spin, b.spin);
  }
  // Span about 0.6 m tip to tip.
  double span = 0.0;
  for (const Rotor& r : m.rotors)
    span = std::max(span, 2.0 * (r.p_in_D.head<2>().norm() + r.radius_m));
  EXPECT_NEAR(span, 0.6, 1e-12);
}

// Discs of neighbouring rotors in one plane never overlap (props would strike), for every model.
TEST(ScenarioDroneModel, GivenEveryModelWhenLaidOutThenNoTwoDiscsInOnePlaneOverlapMuch) {
  for (const auto& name : builtin_drone_names()) {
    const DroneModel m = *builtin_drone(name);
    for (std::size_t i = 0; i < m.rotors.size(); ++i) {
      for (std::size_t j = i + 1; j < m.rotors.size(); ++j) {
        const Rotor& a = m.rotors[i];
        const Rotor& b = m.rotors[j];
        if (std::abs(a.p_in_D.z() - b.p_in_D.z()) > 1e-9) continue;  // a coaxial pair
        // The paper's stacked-arm DJI quads overlap front and rear discs in top view by design
        // (drone_model.cpp); every other airframe keeps its discs apart.
        const bool stacked = name == "dji_mini_3_pro" || name == "dji_mavic_2" ||
                             name == "dji_m30t";
        if (!stacked) {
          EXPECT_GE((a.p_in_D - b.p_in_D).norm(), a.radius_m + b.radius_m - 1e-9)
              << name << " rotors " << i << ", " << j;
        }
      }
    }
  }
}

TEST(ScenarioDroneModel, GivenQuadPlusWhenLaidOutThenRotorsOnTheAxes) {
  // X500 '+': L = W = 0.754 m, r = 0.127 m: hubs 0.250 m out on each axis.
  const DroneModel m = *builtin_drone("x500_plus");
  ASSERT_EQ(m.rotors.size(), 4u);
  EXPECT_LT((m.rotors[0].p_in_D.head<2>() - Eigen::Vector2d(0.0, -0.250)).norm(), 1e-12);
  EXPECT_LT((m.rotors[1].p_in_D.head<2>() - Eigen::Vector2d(0.0, 0.250)).norm(), 1e-12);
  EXPECT_LT((m.rotors[2].p_in_D.head<2>() - Eigen::Vector2d(0.250, 0.0)).norm(), 1e-12);
  EXPECT_LT((m.rotors[3].p_in_D.head<2>() - Eigen::Vector2d(-0.250, 0.0)).norm(), 1e-12);
  EXPECT_EQ(m.rotors[0].spin, SpinDirection::kCounterClockwise);  // right
  EXPECT_EQ(m.rotors[2].spin, SpinDirection::kClockwise);         // front
}

TEST(ScenarioDroneModel, GivenQuadHWhenLaidOutThenQuadXHubsWithEverySpinReversed) {
  const DroneModel h = *builtin_drone("h_quad_5in");
  const auto x = layout_rotors(RotorLayout::kQuadX, h.size_m, 0.065, 2, 216.0);
  ASSERT_EQ(h.rotors.size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    EXPECT_LT((h.rotors[i].p_in_D - x[i].p_in_D).norm(), 1e-12);
    EXPECT_NE(h.rotors[i].spin, x[i].spin);
  }
  // 0.223 m motor-to-motor diagonal (Manta 5 SE).
  EXPECT_NEAR((h.rotors[0].p_in_D - h.rotors[1].p_in_D).head<2>().norm(), 0.223, 0.001);
}

TEST(ScenarioDroneModel, GivenOctoXWhenLaidOutThenEightRotorsOnTheWheelbaseCircle) {
  // S1000+: 1.045 m wheelbase, arms at 22.5 + 45k deg, alternating spins.
  const DroneModel m = *builtin_drone("dji_s1000_octo");
  ASSERT_EQ(m.rotors.size(), 8u);
  for (std::size_t k = 0; k < 8; ++k) {
    const Eigen::Vector2d p = m.rotors[k].p_in_D.head<2>();
    EXPECT_NEAR(2.0 * p.norm(), 1.045, 0.001) << k;
    EXPECT_NEAR(std::atan2(p.y(), p.x()), std::remainder(kPi / 8.0 + k * kPi / 4.0, 2.0 * kPi),
                1e-9)
        << k;
    EXPECT_NE(m.rotors[k].spin, m.rotors[(k + 1) % 8].spin);
  }
}

TEST(ScenarioDroneModel, GivenCoaxialX8WhenLaidOutThenFourArmsWithCounterRotatingPairs) {
  const DroneModel m = *builtin_drone("coaxial_x8");
  ASSERT_EQ(m.rotors.size(), 8u);
  for (std::size_t k = 0; k < 4; ++k) {
    const Rotor& up = m.rotors[k];
    const Rotor& low = m.rotors[k + 4];
    EXPECT_LT((up.p_in_D.head<2>() - low.p_in_D.head<2>()).norm(), 1e-12) << "one arm";
    EXPECT_NEAR(up.p_in_D.z() - low.p_in_D.z(), 0.10, 1e-12);
    EXPECT_DOUBLE_EQ(up.p_in_D.z(), 0.5 * m.size_m.z());
    EXPECT_NE(up.spin, low.spin) << "a coaxial pair turns both ways";
  }
  // 0.65 m motor-to-motor diagonal.
  EXPECT_NEAR((m.rotors[0].p_in_D - m.rotors[1].p_in_D).head<2>().norm(), 0.65, 0.001);
  EXPECT_THROW(layout_rotors(RotorLayout::kCoaxialX8, m.size_m, 0.165, 2, 50.0, 0.0),
               std::invalid_argument);
}

TEST(ScenarioDroneModel, GivenTooLargeRotorsWhenLaidOutThenItThrows) {
  EXPECT_THROW(layout_rotors(RotorLayout::kQuadX, {0.2, 0.2, 0.05}, 0.11, 2, 100.0),
               std::invalid_argument);
  EXPECT_THROW(layout_rotors(RotorLayout::kHexX, {0.2, 0.2, 0.05}, 0.11, 2, 100.0),
               std::invalid_argument);
  EXPECT_THROW(layout_rotors(RotorLayout::kOctoX, {0.2, 0.2, 0.05}, 0.11, 2, 100.0),
               std::invalid_argument);
  EXPECT_THROW(layout_rotors(RotorLayout::kQuadPlus, {0.2, 0.2, 0.05}, 0.11, 2, 100.0),
               std::invalid_argument);
}

TEST(ScenarioDroneModel, GivenRotorWhenTimeAdvancesThenPhaseIsTwoPiRpsTPlusOffsetExactly) {
  Rotor r;
  r.rev_per_s = 123.4;
  r.phase_offset_rad = 0.77;
  r.spin = SpinDirection::kClockwise;
  for (double t : {0.0, 1e-4, 0.0123, 1.5, 19.987}) {
    EXPECT_DOUBLE_EQ(r.phase_rad(t), 2.0 * kPi * 123.4 * t + 0.77) << t;
    // Clockwise: the blade azimuth about +z_D is minus the phase, wrapped to [-pi, pi).
    const double expected = std::remainder(-(2.0 * kPi * 123.4 * t + 0.77), 2.0 * kPi);
    EXPECT_NEAR(std::remainder(r.blade_azimuth_D_rad(t) - expected, 2.0 * kPi), 0.0, 1e-9) << t;
    EXPECT_GE(r.blade_azimuth_D_rad(t), -kPi);
    EXPECT_LT(r.blade_azimuth_D_rad(t), kPi);
  }
}

TEST(ScenarioDroneModel, GivenWorldWhenQueriedThenEachRotorPhaseIsTwoPiRpsTPlusItsOffset) {
  const World w(load_scenario(test::scenario_path("indoor_default")), 11);
  const DroneModel& m = w.drone_model();
  const DroneModel nominal = *builtin_drone("dji_mini_3_pro");
  for (double t : {0.0, 0.5, 3.217, 24.9}) {
    const DroneState s = w.drone(t);
    ASSERT_EQ(s.rotors.size(), 4u);
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_DOUBLE_EQ(s.rotors[i].phase_rad,
                       2.0 * kPi * m.rotors[i].rev_per_s * t + m.rotors[i].phase_offset_rad);
      // Per-seed speed within the configured +-2 % of nominal; offsets in [0, 2 pi).
      EXPECT_LE(std::abs(m.rotors[i].rev_per_s / nominal.rotors[i].rev_per_s - 1.0), 0.02 + 1e-12);
      EXPECT_GE(m.rotors[i].phase_offset_rad, 0.0);
      EXPECT_LT(m.rotors[i].phase_offset_rad, 2.0 * kPi);
      // Hub in W = p + R p_D.
      EXPECT_LT((s.rotors[i].hub_W - (s.p_W + s.q_WD * m.rotors[i].p_in_D)).norm(), 1e-12);
    }
  }
}

TEST(ScenarioDroneModel, GivenExplicitPhaseOffsetsWhenRealisedThenTheyAreUsed) {
  std::mt19937_64 rng = make_rng(3, "test");
  const DroneModel m = realise_drone(*builtin_drone("dji_mavic_2"), 0.0,
                                     std::vector<double>{0.1, 0.2, 0.3, 0.4}, rng);
  EXPECT_DOUBLE_EQ(m.rotors[2].phase_offset_rad, 0.3);
  EXPECT_DOUBLE_EQ(m.rotors[2].rev_per_s, builtin_drone("dji_mavic_2")->rotors[2].rev_per_s);
  EXPECT_THROW(realise_drone(m, 0.0, std::vector<double>{0.1}, rng), std::invalid_argument);
}

}  // namespace
}  // namespace mmeloc::scenario
