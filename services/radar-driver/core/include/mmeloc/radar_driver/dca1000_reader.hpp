#pragma once
// Raw ADC captures of a DCA1000EVM (".bin": little-endian int16, nothing but samples). The chirp
// configuration used for the capture gives the layout; the file must hold whole frames of it.
//
// Complex capture as TI's tools read it: each receiver's stream comes in groups of four int16
// (I[n], I[n+1], Q[n], Q[n+1]); after pairing, samples run fastest, then the virtual antenna
// (TX slot major, receiver minor), then the chirp loop: exactly RadarCube's order. Real capture:
// one int16 per sample in the same order.

#include <cstddef>
#include <cstdint>
#include <fstream>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/radar_cube.hpp"

namespace mmeloc::radar_driver {

struct Dca1000Layout {
  RadarCubeShape shape;
  bool complex_samples = true;

  /// [byte] 2 int16 per complex sample, 1 per real sample.
  std::size_t bytes_per_frame() const { return shape.size() * (complex_samples ? 4u : 2u); }
  /// "256 samples x 12 virtual antennas x 64 loops, complex int16"
  std::string describe() const;
};

/// The layout a capture with this chirp configuration has.
Dca1000Layout dca1000_layout(const ChirpConfig& chirp);

/// A capture that does not fit its layout, or cannot be read.
class Dca1000Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Decodes one frame's bytes into `cube` (resized to the layout's shape). Throws Dca1000Error if
/// `bytes` is not exactly one frame, or if a complex layout has an odd number of samples per chirp
/// (the (I, I, Q, Q) grouping pairs samples).
void decode_dca1000_frame(std::span<const std::uint8_t> bytes, const Dca1000Layout& layout,
                          RadarCube& cube);

/// Sequential reader of a capture file.
class Dca1000Reader {
 public:
  /// Opens `file`; throws Dca1000Error if it cannot be read or its size is not a whole, non-zero
  /// number of frames.
  Dca1000Reader(const std::string& file, const Dca1000Layout& layout);

  std::size_t num_frames() const { return num_frames_; }
  const Dca1000Layout& layout() const { return layout_; }
  /// Reads the next frame into `cube` (frame_number = its index); false after the last.
  bool read_frame(RadarCube& cube);
  /// Positions the reader before frame `index` (< num_frames()).
  void seek_frame(std::size_t index);

 private:
  std::string file_;
  Dca1000Layout layout_;
  std::ifstream in_;
  std::size_t num_frames_ = 0;
  std::size_t next_frame_ = 0;
  std::vector<std::uint8_t> bytes_;
};

}  // namespace mmeloc::radar_driver
