#pragma once
// Ground truth of the radar simulator: what each synthesised scatterer is (ScattererTruth), and
// the label each detected point gets (PointLabel, in a vector parallel to the frame's points:
// RadarPoint itself carries no truth, so simulated and real frames stay the same type).

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::radar_driver {

/// What produced a detection.
enum class PointLabelKind : std::uint8_t {
  kDrone = 0,   ///< a body scattering centre of the target drone
  kPropeller,   ///< a blade point of the target drone (micro-Doppler)
  kMultipath,   ///< a drone seen via a bounce off a plane (ghost)
  kClutter,     ///< a reflector of the static scene (residual after clutter removal)
  kDistractor,  ///< ball, bird, light (object_id: the scenario's distractor id)
  kOtherDrone,  ///< another drone, body or blades (object_id: its distractor id)
  kNoise,       ///< no scatterer within the gate: thermal noise or processing artefact
};
inline constexpr int kPointLabelKindCount = 7;

/// "drone", "propeller", "multipath", "clutter", "distractor", "other_drone", "noise".
const char* to_string(PointLabelKind kind);

/// The target drone's own returns (body or blades); everything else is a non-drone point.
constexpr bool is_target_drone(PointLabelKind kind) {
  return kind == PointLabelKind::kDrone || kind == PointLabelKind::kPropeller;
}

/// One scatterer of one frame, as the radar sees it at the middle of the frame's chirps.
/// "Apparent" quantities are those of the path: half the path length as range, half its rate as
/// radial velocity, and for a bounce the direction the virtual array sees (the mean of the
/// departure and arrival directions).
struct ScattererTruth {
  PointLabelKind kind = PointLabelKind::kNoise;
  /// Target drone 0; distractor or other-drone id; for clutter the reflector index; for
  /// multipath the id of the imaged drone.
  int object_id = 0;
  /// Body centre or blade point index; for clutter the surface (index into Scene::planes, -1
  /// the ceiling mesh, -2 - i box i); for multipath the plane index.
  int part = 0;
  Eigen::Vector3d p_R = Eigen::Vector3d::Zero();           ///< [m] apparent position, radar frame
  Eigen::Vector3d direction_R = Eigen::Vector3d::UnitZ();  ///< unit, apparent direction
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();           ///< [m] the physical scatterer in W
  double range_m = 0.0;                                    ///< [m] apparent
  double radial_velocity_mps = 0.0;                        ///< [m/s] apparent, positive receding
  double rcs_m2 = 0.0;                                     ///< [m^2] this frame's
  double amplitude = 0.0;  ///< [counts] IF tone amplitude per sample (radar equation)
  /// [counts] rms over the frame's loops of what clutter removal leaves (0 for a static
  /// reflector, ~amplitude for a target moving through several Doppler cycles).
  double effective_amplitude = 0.0;
  /// [dB] matched-filter SNR of `effective_amplitude` over one antenna's samples and loops
  /// (N L A^2 / noise power); the Hann-windowed chain reports about 3.5 dB less, bin-centred.
  double expected_snr_db = 0.0;
  bool is_static = false;       ///< identical in every chirp (cancelled by clutter removal)
  bool doppler_spread = false;  ///< velocity changes within the frame (blades, wings)
};

/// The label of one detected point.
struct PointLabel {
  PointLabelKind kind = PointLabelKind::kNoise;
  int object_id = -1;        ///< of the matched scatterer (-1: noise)
  int scatterer = -1;        ///< index into the frame's ScattererTruth vector (-1: noise)
  float match_distance = 0;  ///< [1] normalised distance to it (see label_points)
};

/// Distance scales of the matching, in SI units (from SimLabelParams and the chain's figures).
struct LabelMatchScales {
  double range_m = 0.0627;         ///< [m]
  double velocity_mps = 0.617;     ///< [m/s]
  double angle_rad = 0.1745;       ///< [rad]
  double max_velocity_mps = 4.93;  ///< [m/s] the chain's unambiguous +- velocity (wrapping)
  double gate = 3.0;               ///< [1]
  /// The chain subtracts the per-frame mean (static clutter removal): a scatterer competes with
  /// what survives it (effective_amplitude) and static reflectors are no candidates. Without it
  /// every scatterer competes with its full amplitude.
  bool clutter_removed = true;
};

/// Labels each point by the scatterer that most plausibly produced it.
///
/// For point p and scatterer s the normalised distance is
///   d^2 = ((r_p - r_s) / s_r)^2 + (wrap(v_p - v_s) / s_v)^2 + (angle(u_p, u_s) / s_a)^2,
/// wrap() folding into +-max_velocity (the chain aliases alike); the velocity term is left out
/// for scatterers whose velocity spreads within the frame (blades). Candidates are the scatterers
/// with d <= gate that are not static (clutter removal cancels those exactly; with
/// `clutter_removed` false static ones are candidates too); the point takes the candidate with
/// the largest effective_amplitude exp(-d^2 / 2) (amplitude exp(-d^2 / 2) without clutter
/// removal), i.e. the one that puts the most power into its cell under a Gaussian resolution
/// cell. Without a candidate it is noise.
void label_points(std::span<const RadarPoint> points, std::span<const ScattererTruth> truth,
                  const LabelMatchScales& scales, std::vector<PointLabel>& labels);

}  // namespace mmeloc::radar_driver
