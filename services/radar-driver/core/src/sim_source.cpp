#include "mmeloc/radar_driver/sim_source.hpp"

#include <cmath>
#include <numbers>

#include "mmeloc/scenario/time.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mmeloc::radar_driver {

LabelMatchScales label_match_scales(const SimLabelParams& labels, const ChainFigures& figures,
                                    bool clutter_removed) {
  LabelMatchScales s;
  s.clutter_removed = clutter_removed;
  s.range_m = labels.range_scale_bins * figures.range_bin_m;
  s.velocity_mps = labels.velocity_scale_bins * figures.velocity_bin_mps;
  s.angle_rad = labels.angle_scale_deg * std::numbers::pi / 180.0;
  s.max_velocity_mps = figures.max_velocity_mps;
  s.gate = labels.gate;
  return s;
}

SimulatedRadarSource::SimulatedRadarSource(const scenario::World& world,
                                           const geometry::Calibration& calibration,
                                           const ChirpConfig& chirp,
                                           const ProcessingParams& processing,
                                           const SimParams& params, std::uint64_t seed,
                                           std::int64_t start_ns)
    : world_(&world),
      simulator_(world, calibration, chirp, params, seed),
      processor_(chirp, calibration.radar, processing),
      scales_(label_match_scales(params.labels, processor_.figures(),
                                 processing.static_clutter_removal)),
      start_ns_(start_ns),
      period_ns_(std::llround(chirp.frame_period_s * 1e9)),
      cube_(simulator_.shape()) {}

std::int64_t SimulatedRadarSource::next_frame_start_ns() const {
  return start_ns_ + static_cast<std::int64_t>(frame_number_) * period_ns_;
}

bool SimulatedRadarSource::next(RadarFrame& frame, std::vector<PointLabel>& labels) {
  const std::int64_t t_ns = next_frame_start_ns();
  if (scenario::to_seconds(t_ns) > world_->duration_s()) return false;
  simulator_.synthesize(t_ns, cube_, truth_);
  cube_.frame_number = frame_number_;
  processor_.process(cube_, frame);
  label_points(frame.points, truth_, scales_, labels);
  ++frame_number_;
  return true;
}

}  // namespace mmeloc::radar_driver
