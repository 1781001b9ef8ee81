#include "mmeloc/radar_driver/dca1000_reader.hpp"

#include <filesystem>
#include <system_error>

#include "byte_io.hpp"

namespace mmeloc::radar_driver {

using detail::load_i16;

std::string Dca1000Layout::describe() const {
  return std::to_string(shape.num_samples) + " samples x " + std::to_string(shape.num_virtual) +
         " virtual antennas x " + std::to_string(shape.num_loops) + " loops, " +
         (complex_samples ? "complex" : "real") + " int16 (" + std::to_string(bytes_per_frame()) +
         " bytes per frame)";
}

Dca1000Layout dca1000_layout(const ChirpConfig& chirp) {
  Dca1000Layout l;
  l.shape = {chirp.num_loops, chirp.num_virtual_antennas(), chirp.num_adc_samples};
  l.complex_samples = chirp.complex_adc;
  return l;
}

void decode_dca1000_frame(std::span<const std::uint8_t> bytes, const Dca1000Layout& layout,
                          RadarCube& cube) {
  if (bytes.size() != layout.bytes_per_frame()) {
    throw Dca1000Error("DCA1000 frame of " + std::to_string(bytes.size()) +
                       " bytes does not match the layout " + layout.describe());
  }
  if (layout.complex_samples && layout.shape.num_samples % 2 != 0) {
    throw Dca1000Error("complex DCA1000 capture needs an even number of samples per chirp, got " +
                       std::to_string(layout.shape.num_samples));
  }
  if (!(cube.shape == layout.shape)) cube.resize(layout.shape);
  std::complex<float>* out = cube.samples.data();
  const std::uint8_t* in = bytes.data();
  const std::size_t n = layout.shape.size();
  if (layout.complex_samples) {
    // (I[n], I[n+1], Q[n], Q[n+1]) -> x[n] = I[n] + j Q[n], x[n+1] = I[n+1] + j Q[n+1].
    for (std::size_t k = 0; k < n; k += 2, in += 8) {
      out[k] = {static_cast<float>(load_i16(in)), static_cast<float>(load_i16(in + 4))};
      out[k + 1] = {static_cast<float>(load_i16(in + 2)), static_cast<float>(load_i16(in + 6))};
    }
  } else {
    for (std::size_t k = 0; k < n; ++k, in += 2) out[k] = {static_cast<float>(load_i16(in)), 0.0f};
  }
}

Dca1000Reader::Dca1000Reader(const std::string& file, const Dca1000Layout& layout)
    : file_(file), layout_(layout) {
  std::error_code ec;
  const auto size = std::filesystem::file_size(file, ec);
  if (ec) throw Dca1000Error(file + ": cannot be read (" + ec.message() + ")");
  const std::size_t frame = layout.bytes_per_frame();
  if (frame == 0) throw Dca1000Error(file + ": empty frame layout " + layout.describe());
  if (size == 0 || size % frame != 0) {
    throw Dca1000Error(file + ": " + std::to_string(size) +
                       " bytes is not a whole number of frames of " + layout.describe() + " (" +
                       std::to_string(size / frame) + " frames and " +
                       std::to_string(size % frame) + " bytes left over)");
  }
  num_frames_ = static_cast<std::size_t>(size / frame);
  in_.open(file, std::ios::binary);
  if (!in_) throw Dca1000Error(file + ": cannot be opened");
  bytes_.resize(frame);
}

bool Dca1000Reader::read_frame(RadarCube& cube) {
  if (next_frame_ >= num_frames_) return false;
  in_.read(reinterpret_cast<char*>(bytes_.data()), static_cast<std::streamsize>(bytes_.size()));
  if (in_.gcount() != static_cast<std::streamsize>(bytes_.size())) {
    throw Dca1000Error(file_ + ": short read in frame " + std::to_string(next_frame_));
  }
  decode_dca1000_frame(bytes_, layout_, cube);
  cube.frame_number = static_cast<std::uint32_t>(next_frame_);
  cube.stamp_ns = 0;
  ++next_frame_;
  return true;
}

void Dca1000Reader::seek_frame(std::size_t index) {
  if (index >= num_frames_) {
    throw Dca1000Error(file_ + ": frame " + std::to_string(index) + " of " +
                       std::to_string(num_frames_));
  }
  in_.clear();
  in_.seekg(static_cast<std::streamoff>(index * layout_.bytes_per_frame()));
  next_frame_ = index;
}

}  // namespace mmeloc::radar_driver
