#include "mmeloc/scenario/drone_model.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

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
                                 int blade_count, double rev_per_s) {
  const double hl = 0.5 * size_m.x(), hw = 0.5 * size_m.y(), z = 0.5 * size_m.z();
  std::vector<Rotor> rotors;
  auto add = [&](double x, double y, SpinDirection spin) {
    Rotor r;
    r.p_in_D = {x, y, z};
    r.radius_m = radius_m;
    r.blade_count = blade_count;
    r.rev_per_s = rev_per_s;
    r.spin = spin;
    rotors.push_back(r);
  };
  switch (layout) {
    case RotorLayout::kQuadX: {
      const double x = hl - radius_m, y = hw - radius_m;
      if (!(x >= 0.0) || !(y >= 0.0)) {
        throw std::invalid_argument("rotor radius larger than half the body footprint");
      }
      add(x, -y, SpinDirection::kCounterClockwise);  // front right
      add(-x, y, SpinDirection::kCounterClockwise);  // rear left
      add(x, y, SpinDirection::kClockwise);          // front left
      add(-x, -y, SpinDirection::kClockwise);        // rear right
      break;
    }
    case RotorLayout::kHexX: {
      // Azimuths 30 + 60k deg: |x| <= R cos 30, |y| <= R.
      const double ring =
          std::min((hl - radius_m) / std::cos(std::numbers::pi / 6.0), hw - radius_m);
      if (!(ring > 0.0))
        throw std::invalid_argument("rotor radius too large for a hexacopter body");
      for (int k = 0; k < 6; ++k) {
        const double az = std::numbers::pi / 6.0 + k * std::numbers::pi / 3.0;
        add(ring * std::cos(az), ring * std::sin(az),
            k % 2 == 0 ? SpinDirection::kCounterClockwise : SpinDirection::kClockwise);
      }
      break;
    }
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
    m.rotors = layout_rotors(e.layout, m.size_m, e.rotor_radius_m, e.blade_count, e.rev_per_s);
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
