#pragma once
// A DCA1000 raw capture through the host-side FMCW chain, one RadarFrame per raw frame, stamped
// as the radar-driver node publishes them: a capture has no clock, so frame k (counted from the
// first frame read, across loops) is stamped k x the .cfg's frame period. Used by the node's
// dca1000 source and by mmeloc-evaluate's file input.

#include <cstdint>
#include <string>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/dca1000_reader.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/radar_cube.hpp"
#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::radar_driver {

class Dca1000Source {
 public:
  /// Opens `file` with the layout of `chirp` (throws Dca1000Error as Dca1000Reader does) and
  /// builds the chain (throws std::invalid_argument as FmcwProcessor does). `loop`: start over at
  /// the end instead of stopping.
  Dca1000Source(const std::string& file, const ChirpConfig& chirp,
                const geometry::RadarAntennaGeometry& antennas, const ProcessingParams& params,
                bool loop = false);

  /// The next frame's points (stamp_ns = k x period, frame_number = its index in the file);
  /// false at the end of the capture (never when looping a non-empty capture).
  bool next(RadarFrame& frame);

  std::size_t num_frames() const { return reader_.num_frames(); }
  std::int64_t period_ns() const { return period_ns_; }
  std::int64_t frames_delivered() const { return k_; }

 private:
  Dca1000Reader reader_;
  FmcwProcessor chain_;
  RadarCube cube_;
  std::int64_t period_ns_;
  bool loop_;
  std::int64_t k_ = 0;
};

}  // namespace mmeloc::radar_driver
