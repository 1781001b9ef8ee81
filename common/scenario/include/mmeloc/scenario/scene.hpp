#pragma once
// The static scene around the pad, described for both sensors: every surface has a diffuse
// visual reflectance (event camera) and a radar power reflectivity (mmWave radar).

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mmeloc::scenario {

enum class Environment { kIndoor, kOutdoor };
std::string_view to_string(Environment environment);

/// A planar rectangle (or an unbounded plane) in W.
struct Plane {
  std::string name;                                     ///< "ground", "wall_+x", "ceiling", ...
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();    ///< [m] centre of the rectangle
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  ///< unit, pointing into the room/sky
  Eigen::Vector3d u_W = Eigen::Vector3d::UnitX();       ///< unit, in-plane first half-extent axis
  /// [m] half-extents along u_W and normal_W x u_W; infinity for an unbounded plane.
  Eigen::Vector2d half_extent_m{std::numeric_limits<double>::infinity(),
                                std::numeric_limits<double>::infinity()};
  double reflectance = 0.3;         ///< [0..1] diffuse visual reflectance
  double radar_reflectivity = 0.5;  ///< [0..1] radar power reflection coefficient
};

/// A box (furniture, a parked vehicle, a building), yawed about z_W.
struct Box {
  std::string name;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d size_m = Eigen::Vector3d::Ones();    ///< [m] along its own x, y, z
  double yaw_rad = 0.0;                                ///< [rad] about z_W
  double reflectance = 0.3;                            ///< [0..1]
  double radar_reflectivity = 0.5;                     ///< [0..1]
};

/// The protective net under an indoor flight-lab ceiling: a horizontal square-cell wire grid.
/// It is the overhead background the upward camera sees behind the drone, and a source of
/// spurious radar returns.
struct CeilingMesh {
  double height_m = 5.0;                    ///< [m] z of the net
  double cell_m = 0.05;                     ///< [m] wire spacing (square cells)
  double wire_diameter_m = 0.002;           ///< [m]
  Eigen::Vector2d half_extent_m{5.0, 4.0};  ///< [m] (x, y), centred over the pad
  double reflectance = 0.5;                 ///< [0..1]
  double radar_reflectivity = 0.3;          ///< [0..1]
};

/// Rain falling over an outdoor pad: drops of the Marshall-Palmer size distribution for this
/// rate, at their terminal speeds (the event camera's model: services/event-driver/README.md).
struct Rain {
  double rate_mm_per_h = 2.0;  ///< [mm/h] rain rate R (light 1-2.5, moderate 2.5-7.5, heavy above)
};

struct Scene {
  Environment environment = Environment::kIndoor;
  double illuminance_lux = 400.0;  ///< [lx] ambient illuminance at the drone (weak 50, normal 400)
  std::vector<Plane> planes;       ///< ground first, then walls and ceiling (indoor)
  std::vector<Box> boxes;
  std::optional<CeilingMesh> ceiling_mesh;
  std::optional<Rain> rain;  ///< outdoors only

  /// [m] height of the lowest overhead obstacle (mesh or ceiling); infinity outdoors.
  double overhead_limit_m() const;
  const Plane* find_plane(std::string_view name) const;
};

}  // namespace mmeloc::scenario
