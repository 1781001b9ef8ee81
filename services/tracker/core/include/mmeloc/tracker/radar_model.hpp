#pragma once
/// @file
/// Radar tracking model (paper §4.1.1). Each radar point gives the distance D (eq. 3) and unit
/// direction v in the radar frame R (eq. 4); in the camera frame E it is
///   P_E = R_ER (D v) + t_ER
/// (the paper writes P_E = D v + t_ER for R_ER = I). An object's position in a scan is the
/// centroid of its aligned points, and its coarse translation between consecutive scans is
///   U_E^i = P_E^i - P_E^{i-1}                                                        (eq. 5)
/// Scans (200 Hz, slower over UART) and event slices (1 kHz) are not simultaneous: the model keeps
/// the last few scans and serves each slice the scan nearest in time within a maximum age; every
/// datum keeps its own stamp.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <mmeloc/radar_driver/radar_frame.hpp>
#include <span>
#include <vector>

#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

/// A radar point that passed the input checks, in both frames.
struct RadarPointE {
  Eigen::Vector3d p_E{0.0, 0.0, 0.0};  ///< [m] camera frame: R_ER (D v) + t_ER
  Eigen::Vector3d v_R{0.0, 0.0, 1.0};  ///< [1] unit direction, radar frame
  double range_m = 0.0;                ///< [m] D, from the radar origin
  double doppler_mps = 0.0;            ///< [m/s] positive moving away
  std::uint32_t index = 0;             ///< position of the point in the scan as given
};

/// One accepted scan: its valid points and the decisions about all of its points.
struct RadarScanE {
  std::int64_t stamp_ns = 0;  ///< [ns] pad clock
  std::uint64_t seq = 0;      ///< 1 for the first accepted scan, +1 per scan
  std::vector<RadarPointE> points;
  ScanDecisions decisions;  ///< one per input point (invalid ones kInvalid)
};

/// What one scan says about one object (the aligned points' summary).
struct RadarObservation {
  std::int64_t stamp_ns = 0;                  ///< [ns] the scan's stamp
  std::uint64_t seq = 0;                      ///< the scan's sequence number
  double D_m = 0.0;                           ///< [m] median range of the points
  Eigen::Vector3d v_R{0.0, 0.0, 1.0};         ///< [1] normalised mean direction, frame R
  Eigen::Vector3d centroid_E{0.0, 0.0, 0.0};  ///< [m] P_E, centroid of the points, frame E
  std::uint32_t count = 0;                    ///< points
};

class RadarTrackingModel {
 public:
  RadarTrackingModel(const RadarParams& params, const Eigen::Isometry3d& T_ER);

  /// Checks and transforms a scan; points with NaN/inf, absurd range or Doppler, or a position
  /// that disagrees with their range are skipped and counted. Returns the stored scan, or
  /// nullptr (counted) when the stamp is not after the newest scan's.
  RadarScanE* add_scan(std::int64_t stamp_ns, std::span<const radar_driver::RadarPoint> points,
                       Counters& counters);

  /// The stored scan nearest in time to t_ns if within the maximum age, else nullptr.
  RadarScanE* scan_for(std::int64_t t_ns);
  /// The newest accepted scan, or nullptr.
  [[nodiscard]] const RadarScanE* newest() const;

  /// D, v and P_E of the given points of a scan (indices into scan.points); count 0 if empty.
  [[nodiscard]] static RadarObservation observe(const RadarScanE& scan,
                                                std::span<const std::uint32_t> point_indices);

  [[nodiscard]] const Eigen::Isometry3d& T_ER() const { return T_ER_; }
  void reset();

 private:
  RadarParams params_;
  Eigen::Isometry3d T_ER_;
  std::vector<RadarScanE> ring_;  // history_scans slots, reused
  std::size_t next_ = 0;          // slot the next scan goes to
  std::size_t stored_ = 0;
  std::uint64_t seq_ = 0;
};

}  // namespace mmeloc::tracker
