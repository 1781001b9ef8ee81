#pragma once
// The radar driver's simulated source: RadarSimulator -> FmcwProcessor (exactly the chain a real
// DCA1000 capture goes through) -> ground-truth labels, one RadarFrame per frame period of the
// chirp configuration.

#include <cstdint>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/radar_cube.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"
#include "mmeloc/radar_driver/sim_params.hpp"
#include "mmeloc/radar_driver/sim_radar.hpp"
#include "mmeloc/radar_driver/sim_truth.hpp"

namespace mmeloc::scenario {
class World;
}

namespace mmeloc::radar_driver {

/// The label-matching scales of `labels` for a chain with these figures, which removes static
/// clutter or not (ProcessingParams::static_clutter_removal).
LabelMatchScales label_match_scales(const SimLabelParams& labels, const ChainFigures& figures,
                                    bool clutter_removed = true);

class SimulatedRadarSource {
 public:
  /// Frame k starts at start_ns + k * frame period (scenario time). `world` must outlive the
  /// source.
  SimulatedRadarSource(const scenario::World& world, const geometry::Calibration& calibration,
                       const ChirpConfig& chirp, const ProcessingParams& processing,
                       const SimParams& params, std::uint64_t seed, std::int64_t start_ns = 0);

  /// The next frame: synthesised, processed and labelled. `labels` is parallel to
  /// frame.points. False (and nothing written) once a frame would start after the scenario's
  /// end.
  bool next(RadarFrame& frame, std::vector<PointLabel>& labels);

  /// [ns] start of the frame next() produces next.
  std::int64_t next_frame_start_ns() const;
  std::uint32_t frames_produced() const { return frame_number_; }

  const RadarCube& last_cube() const { return cube_; }
  /// Scatterers of the last frame (PointLabel::scatterer indexes this).
  const std::vector<ScattererTruth>& last_truth() const { return truth_; }
  RadarSimulator& simulator() { return simulator_; }
  FmcwProcessor& processor() { return processor_; }
  const LabelMatchScales& label_scales() const { return scales_; }

 private:
  const scenario::World* world_;
  RadarSimulator simulator_;
  FmcwProcessor processor_;
  LabelMatchScales scales_;
  std::int64_t start_ns_;
  std::int64_t period_ns_;
  std::uint32_t frame_number_ = 0;
  RadarCube cube_;
  std::vector<ScattererTruth> truth_;
};

}  // namespace mmeloc::radar_driver
