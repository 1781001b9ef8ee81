#pragma once
/// @file
/// Front end of the ablation "event camera + GAJO without CCT" (paper §5.4, contributions of each
/// module): the measurements GAJO gets when there is no detection at all. No SAE event filter,
/// no grid detection, no cross-modal radar/event association and no micro-motion check: every
/// event of a slice and every moving radar point of a scan is taken as the drone. The event
/// observation is the mean pixel of all the slice's events; the radar observation the centroid
/// of the latest scan's moving points. What the ablation then measures is what CCT's detection
/// is worth to GAJO.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/optimizer/types.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::evaluate {

struct NaiveFrontEndParams {
  std::size_t min_events = 30;       ///< [1] a slice with fewer events gives no event observation
  double static_doppler_mps = 0.05;  ///< [m/s] radar points slower than this are static clutter
  std::int64_t radar_max_age_ns = 100'000'000;  ///< [ns] a scan further than this from the slice
                                                ///< end is not used
};

class NaiveFrontEnd {
 public:
  explicit NaiveFrontEnd(NaiveFrontEndParams params = {});

  /// One radar scan (stamp = frame start as the radar driver stamps it; points in radar frame R).
  /// Its moving points (finite x, y, z and |doppler| >= static_doppler_mps; static clutter, the
  /// only thing a detection-free front end can reject, is dropped) give the centroid c_R. The scan
  /// replaces the previous one even when nothing in it moves, so stale radar is never reused.
  void feed_radar(std::int64_t stamp_ns, std::span<const radar_driver::RadarPoint> points);

  /// One event slice ending at end_ns -> the measurement GAJO gets, or nullopt when neither
  /// modality has an observation.
  ///  - event: x_px = mean pixel of ALL the slice's events (no filtering), has_event when there
  ///    are at least min_events of them;
  ///  - radar: from the latest scan, when |end_ns - scan stamp| <= radar_max_age_ns (symmetric,
  ///    as CCT's age check) and it had a moving point with |c_R| >= 1e-6 m: D_m = |c_R|,
  ///    v_R = c_R / |c_R|, radar_stamp_ns = scan stamp. has_U is always false (no radar track).
  /// stamp_ns = end_ns and track_id = 1 (one "track": everything).
  std::optional<optimizer::Measurement> feed_events(std::span<const event_driver::Event> events,
                                                    std::int64_t end_ns);

 private:
  NaiveFrontEndParams params_;
  std::optional<Eigen::Vector3d> scan_centroid_R_;  ///< [m] latest scan's moving centroid, frame R
  std::int64_t scan_stamp_ns_ = 0;                  ///< [ns] latest scan's stamp
};

}  // namespace mmeloc::evaluate
