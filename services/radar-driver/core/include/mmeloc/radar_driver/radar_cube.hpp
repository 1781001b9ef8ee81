#pragma once
// One frame of raw complex IF samples, the input of the host-side FMCW chain. Filled by the
// DCA1000 reader from a capture, or by a simulator from the paper's equations (1)-(2).
//
// Standard library only.

#include <complex>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mmeloc::radar_driver {

/// Dimensions of a radar cube. The virtual antenna index is v = tx_slot * num_rx + rx, where
/// tx_slot is the chirp's position within a loop (ChirpConfig::tx_order[tx_slot] is its TX) and
/// rx counts the enabled receivers in ascending order.
struct RadarCubeShape {
  int num_loops = 0;    ///< chirps per TX in the frame (Doppler dimension)
  int num_virtual = 0;  ///< TX slots per loop x receivers
  int num_samples = 0;  ///< ADC samples per chirp (range dimension)

  std::size_t size() const {
    return static_cast<std::size_t>(num_loops) * static_cast<std::size_t>(num_virtual) *
           static_cast<std::size_t>(num_samples);
  }
  bool operator==(const RadarCubeShape&) const = default;
};

/// Complex samples [loop][virtual antenna][sample], samples fastest (the DCA1000's order), in ADC
/// counts. A real-sampled capture has zero imaginary parts.
struct RadarCube {
  RadarCubeShape shape;
  std::vector<std::complex<float>> samples;
  std::uint32_t frame_number = 0;  ///< frame counter of the capture or simulation
  std::int64_t stamp_ns = 0;       ///< [ns] start of the frame's first chirp, 0 if unknown

  RadarCube() = default;
  explicit RadarCube(const RadarCubeShape& s) { resize(s); }
  /// Sets the shape; samples are zeroed only when the size grows.
  void resize(const RadarCubeShape& s) {
    shape = s;
    samples.resize(s.size());
  }
  std::size_t index(int loop, int virt, int sample) const {
    return (static_cast<std::size_t>(loop) * static_cast<std::size_t>(shape.num_virtual) +
            static_cast<std::size_t>(virt)) *
               static_cast<std::size_t>(shape.num_samples) +
           static_cast<std::size_t>(sample);
  }
  std::complex<float>& at(int loop, int virt, int sample) {
    return samples[index(loop, virt, sample)];
  }
  const std::complex<float>& at(int loop, int virt, int sample) const {
    return samples[index(loop, virt, sample)];
  }
};

}  // namespace mmeloc::radar_driver
