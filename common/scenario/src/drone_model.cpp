#include "mmeloc/scenario/drone_model.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace mmeloc::scenario {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;

struct CatalogueEntry {
  const char* name;
  double length_m, width_m, height_m;  // [m] with unfolded propellers
  double mass_kg;                      // [kg]
  RotorLayout layout;
  double rotor_radius_m;  // [m]
  int blade_count;
  double rev_per_s;    // [rev/s] hover
  double rcs_m2;       // [m^2]
  double reflectance;  // [0..1]
  double coaxial_gap_m = 0.0;  // [m] kCoaxialX8: lower disc below the upper one
};

// The paper's drones (section 6.1 sizes, "with unfolded propellers") and a generic hexacopter.
// Every rotor disc lies inside the paper's envelope with its hub a radius in from two sides (the
// Mini 3 Pro's 6-inch props; smaller-than-real discs for the Mavic 2 and M30T, whose quoted sizes
// are tighter than their props); front and rear discs may overlap in top view, as on the real
// stacked-arm airframes. Hover speeds follow prop size and weight; RCS are 77 GHz estimates for
// the airframe seen from below.
constexpr CatalogueEntry kCatalogue[] = {
    {"dji_mini_3_pro", 0.25, 0.36, 0.07, 0.249, RotorLayout::kQuadX, 0.076, 2, 140.0, 0.01, 0.25},
    {"dji_mavic_2", 0.32, 0.24, 0.08, 0.907, RotorLayout::kQuadX, 0.07, 2, 115.0, 0.02, 0.2},
    {"dji_m30t", 0.49, 0.61, 0.22, 3.77, RotorLayout::kQuadX, 0.16, 2, 80.0, 0.08, 0.2},
    {"hexacopter", 0.56, 0.60, 0.15, 2.5, RotorLayout::kHexX, 0.10, 2, 90.0, 0.1, 0.3},
    // docs/airframes.md (rows in brackets): sizes with unfolded props from the published
    // wheelbase and prop diameter where the maker gives no such size (D there), hover speeds
    // n = sqrt(m g / (N C_T rho D^4)) with C_T = 0.0999 calibrated on the Phantom 4 Pro, RCS 77 GHz
    // estimates anchored to measured airframes. Heights the makers do not publish are marked.
    // Holybro X500 V2 [4]: 0.500 m wheelbase, 10 in props, PX4 SITL mass 2.06 kg.
    {"holybro_x500_v2", 0.608, 0.608, 0.30, 2.06, RotorLayout::kQuadX, 0.127, 2, 100.0, 0.05, 0.3},
    // The X500 V2 flown '+' [5]: rotors on the axes at 0.250 m.
    {"x500_plus", 0.754, 0.754, 0.30, 2.06, RotorLayout::kQuadPlus, 0.127, 2, 100.0, 0.05, 0.3},
    // A 5 in H quad [6] (Manta 5 SE class: 0.223 m diagonal, 0.653 kg): a fast-spinning small
    // airframe at the top of the speed range (216 rev/s D).
    {"h_quad_5in", 0.288, 0.288, 0.06, 0.653, RotorLayout::kQuadH, 0.065, 2, 216.0, 0.016, 0.2},
    // Tarot 680 Pro [7], the ~0.9-1.0 m hexacopter: 0.695 m wheelbase, 13 in props, 2.76 kg;
    // height n/f (0.30 m assumed: frame, landing gear and battery).
    {"tarot_680_hex", 0.928, 1.020, 0.30, 2.76, RotorLayout::kHexX, 0.165, 2, 56.0, 0.10, 0.3},
    // DJI S900 [8]: 0.900 m wheelbase, 15 in props, 6.0 kg flying weight (of 8.2 kg MTOW);
    // height n/f (0.45 m assumed, its landing gear).
    {"dji_s900", 1.160, 1.281, 0.45, 6.0, RotorLayout::kHexX, 0.1905, 2, 62.0, 0.13, 0.3},
    // DJI S1000+ [10], the octocopter: 1.045 m wheelbase, 15 in props, 6.0 kg take-off weight,
    // arms at 22.5 + 45k deg, height 0.46 m.
    {"dji_s1000_octo", 1.346, 1.346, 0.46, 6.0, RotorLayout::kOctoX, 0.1905, 2, 53.0, 0.16, 0.3},
    // A coaxial X8 [12] (Tiger Shark class: 13 in props, ~3.0 kg, 50 rev/s with equal thrust
    // shares); wheelbase n/f (0.65 m assumed, typical of 13 in X8 frames: the discs of
    // neighbouring arms clear each other from 0.467 m), lower discs 0.10 m below the upper (n/f).
    {"coaxial_x8", 0.790, 0.790, 0.30, 3.0, RotorLayout::kCoaxialX8, 0.165, 2, 50.0, 0.08, 0.3,
     0.10},
};
}  // namespace

double Rotor::phase_rad(double t_s) const { return kTwoPi * rev_per_s * t_s + phase_offset_rad; }

double Rotor::blade_azimuth_D_rad(double t_s) const {
  // Reduce the turn count first so the wrap stays exact for long times.
  const double turns = rev_per_s * t_s;
  const double frac = turns - std::floor(turns);
  double a = spin_sign() * (kTwoPi * frac + phase_offset_rad);
  a = std::fmod(a + std::numbers::pi, kTwoPi);
  if (a < 0.0) a += kTwoPi;
  return a - std::numbers::pi;
}

std::vector<Rotor> layout_rotors(RotorLayout layout, const Eigen::Vector3d& size_m, double radius_m,
                                 int blade_count, double rev_per_s, double coaxial_gap_m) {
  const double hl = 0.5 * size_m.x(), hw = 0.5 * size_m.y(), z = 0.5 * size_m.z();
  std::vector<Rotor> rotors;
  auto add = [&](double x, double y, SpinDirection spin, double at_z) {
    Rotor r;
    r.p_in_D = {x, y, at_z};
    r.radius_m = radius_m;
    r.blade_count = blade_count;
    r.rev_per_s = rev_per_s;
    r.spin = spin;
    rotors.push_back(r);
  };
  const auto other = [](SpinDirection s) {
    return s == SpinDirection::kClockwise ? SpinDirection::kCounterClockwise
                                          : SpinDirection::kClockwise;
  };
  // Rotors evenly on a circle from `first` azimuth, as large as the footprint allows, spins
  // alternating from CCW.
  auto ring_of = [&](int n, double first, const char* what) {
    double ring = std::numeric_limits<double>::infinity();
    for (int k = 0; k < n; ++k) {
      const double az = first + k * 2.0 * std::numbers::pi / n;
      const double c = std::abs(std::cos(az)), s = std::abs(std::sin(az));
      if (c > 1e-12) ring = std::min(ring, (hl - radius_m) / c);
      if (s > 1e-12) ring = std::min(ring, (hw - radius_m) / s);
    }
    if (!(ring > 0.0)) throw std::invalid_argument(std::string("rotor radius too large for ") + what);
    for (int k = 0; k < n; ++k) {
      const double az = first + k * 2.0 * std::numbers::pi / n;
      add(ring * std::cos(az), ring * std::sin(az),
          k % 2 == 0 ? SpinDirection::kCounterClockwise : SpinDirection::kClockwise, z);
    }
  };
  switch (layout) {
    case RotorLayout::kQuadX:
    case RotorLayout::kQuadH:
    case RotorLayout::kCoaxialX8: {
      const double x = hl - radius_m, y = hw - radius_m;
      if (!(x >= 0.0) || !(y >= 0.0)) {
        throw std::invalid_argument("rotor radius larger than half the body footprint");
      }
      const bool h = layout == RotorLayout::kQuadH;
      const auto spin = [&](SpinDirection s) { return h ? other(s) : s; };
      add(x, -y, spin(SpinDirection::kCounterClockwise), z);  // front right
      add(-x, y, spin(SpinDirection::kCounterClockwise), z);  // rear left
      add(x, y, spin(SpinDirection::kClockwise), z);          // front left
      add(-x, -y, spin(SpinDirection::kClockwise), z);        // rear right
      if (layout == RotorLayout::kCoaxialX8) {
        if (!(coaxial_gap_m > 0.0) || coaxial_gap_m > size_m.z()) {
          throw std::invalid_argument("a coaxial pair needs a gap within the body's height");
        }
        for (int k = 0; k < 4; ++k) {
          const Rotor upper = rotors[static_cast<std::size_t>(k)];
          add(upper.p_in_D.x(), upper.p_in_D.y(), other(upper.spin), z - coaxial_gap_m);
        }
      }
      break;
    }
    case RotorLayout::kQuadPlus: {
      const double x = hl - radius_m, y = hw - radius_m;
      if (!(x > 0.0) || !(y > 0.0)) {
        throw std::invalid_argument("rotor radius larger than half the body footprint");
      }
      add(0.0, -y, SpinDirection::kCounterClockwise, z);  // right
      add(0.0, y, SpinDirection::kCounterClockwise, z);   // left
      add(x, 0.0, SpinDirection::kClockwise, z);          // front
      add(-x, 0.0, SpinDirection::kClockwise, z);         // rear
      break;
    }
    case RotorLayout::kHexX:
      // Azimuths 30 + 60k deg: |x| <= R cos 30, |y| <= R.
      ring_of(6, std::numbers::pi / 6.0, "a hexacopter body");
      break;
    case RotorLayout::kOctoX:
      ring_of(8, std::numbers::pi / 8.0, "an octocopter body");
      break;
    case RotorLayout::kCustom:
      throw std::invalid_argument("a custom layout has no automatic rotor positions");
  }
  return rotors;
}

std::vector<std::string> builtin_drone_names() {
  std::vector<std::string> names;
  for (const auto& e : kCatalogue) names.emplace_back(e.name);
  return names;
}

std::optional<DroneModel> builtin_drone(std::string_view name) {
  for (const auto& e : kCatalogue) {
    if (name != e.name) continue;
    DroneModel m;
    m.name = e.name;
    m.size_m = {e.length_m, e.width_m, e.height_m};
    m.mass_kg = e.mass_kg;
    m.layout = e.layout;
    m.coaxial_gap_m = e.coaxial_gap_m;
    m.rotors = layout_rotors(e.layout, m.size_m, e.rotor_radius_m, e.blade_count, e.rev_per_s,
                             m.coaxial_gap_m);
    m.rcs_m2 = e.rcs_m2;
    m.reflectance = e.reflectance;
    return m;
  }
  return std::nullopt;
}

DroneModel realise_drone(const DroneModel& nominal, double rev_per_s_spread,
                         const std::optional<std::vector<double>>& phase_offsets_rad,
                         std::mt19937_64& rng) {
  if (phase_offsets_rad && phase_offsets_rad->size() != nominal.rotors.size()) {
    throw std::invalid_argument("one phase offset per rotor is needed");
  }
  DroneModel m = nominal;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> phase(0.0, kTwoPi);
  for (std::size_t i = 0; i < m.rotors.size(); ++i) {
    // Always draw both numbers so the stream does not depend on which options are set.
    const double u = unit(rng);
    const double p = phase(rng);
    m.rotors[i].rev_per_s *= 1.0 + rev_per_s_spread * u;
    m.rotors[i].phase_offset_rad = phase_offsets_rad ? (*phase_offsets_rad)[i] : p;
  }
  return m;
}

}  // namespace mmeloc::scenario
