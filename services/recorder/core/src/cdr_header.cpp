#include "mmeloc/recorder/cdr_header.hpp"

#include <algorithm>
#include <cstring>

namespace mmeloc::recorder {

namespace {

class CdrCursor {
 public:
  CdrCursor(std::span<const std::uint8_t> body, bool little) : body_(body), little_(little) {}

  bool align(std::size_t n) {
    pos_ = (pos_ + n - 1) / n * n;
    return pos_ <= body_.size();
  }
  template <class T>
  bool read(T& out) {
    if (!align(sizeof(T)) || pos_ + sizeof(T) > body_.size()) return false;
    std::uint8_t bytes[sizeof(T)];
    std::memcpy(bytes, body_.data() + pos_, sizeof(T));
    if (!little_) {
      for (std::size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(bytes[i], bytes[sizeof(T) - 1 - i]);
    }
    std::memcpy(&out, bytes, sizeof(T));
    pos_ += sizeof(T);
    return true;
  }
  /// CDR string: uint32 length including the terminating NUL, then the characters.
  bool read_string(std::string& out, std::size_t bound) {
    std::uint32_t length = 0;
    if (!read(length) || length == 0 || length - 1 > bound || pos_ + length > body_.size()) {
      return false;
    }
    out.assign(reinterpret_cast<const char*>(body_.data() + pos_), length - 1);
    pos_ += length;
    return true;
  }
  std::size_t position() const { return pos_; }

 private:
  std::span<const std::uint8_t> body_;
  bool little_;
  std::size_t pos_ = 0;
};

}  // namespace

std::optional<HeaderFields> decode_header(std::span<const std::uint8_t> cdr) {
  // Encapsulation: 0x00 0x00 = CDR big endian, 0x00 0x01 = CDR little endian, then 2 option bytes.
  if (cdr.size() < 4 || cdr[0] != 0 || cdr[1] > 1) return std::nullopt;
  CdrCursor c(cdr.subspan(4), cdr[1] == 1);
  HeaderFields h;
  std::int64_t* stamps[] = {&h.t_source_complete_ns, &h.t_driver_out_ns,   &h.t_tracker_in_ns,
                            &h.t_tracker_out_ns,     &h.t_optimizer_in_ns, &h.t_optimizer_out_ns};
  if (!c.read_string(h.pad_id, 16) || !c.read_string(h.frame_id, 32) || !c.read(h.stamp_ns) ||
      !c.read(h.seq)) {
    return std::nullopt;
  }
  for (std::int64_t* s : stamps) {
    if (!c.read(*s)) return std::nullopt;
  }
  return h;
}

std::optional<std::string_view> decode_pad_id(std::span<const std::uint8_t> cdr) {
  // Encapsulation (4 bytes), then the uint32 length of pad_id (NUL included) and its characters.
  if (cdr.size() < 8 || cdr[0] != 0 || cdr[1] > 1) return std::nullopt;
  const bool little = cdr[1] == 1;
  const std::uint32_t length =
      little ? static_cast<std::uint32_t>(cdr[4] | cdr[5] << 8 | cdr[6] << 16 | cdr[7] << 24)
             : static_cast<std::uint32_t>(cdr[7] | cdr[6] << 8 | cdr[5] << 16 | cdr[4] << 24);
  if (length == 0 || length - 1 > 16 || 8 + static_cast<std::size_t>(length) > cdr.size()) {
    return std::nullopt;
  }
  return std::string_view(reinterpret_cast<const char*>(cdr.data() + 8), length - 1);
}

bool restamp_stages(std::span<std::uint8_t> cdr, std::int64_t now_ns) {
  if (cdr.size() < 4 || cdr[0] != 0 || cdr[1] > 1) return false;
  const bool little = cdr[1] == 1;
  CdrCursor c(cdr.subspan(4), little);
  std::string pad, frame;
  std::int64_t stamp = 0;
  std::uint64_t seq = 0;
  if (!c.read_string(pad, 16) || !c.read_string(frame, 32) || !c.read(stamp) || !c.read(seq)) {
    return false;
  }
  // The six int64 stage stamps follow seq (already 8-aligned after it).
  const std::size_t at = 4 + c.position();
  if (at + 6 * sizeof(std::int64_t) > cdr.size()) return false;
  const std::int64_t values[6] = {now_ns, now_ns, 0, 0, 0, 0};
  for (int k = 0; k < 6; ++k) {
    std::uint8_t bytes[8];
    std::memcpy(bytes, &values[k], 8);
    if (!little) std::reverse(bytes, bytes + 8);  // the host is little endian (x86-64, ARM64)
    std::memcpy(cdr.data() + at + 8 * static_cast<std::size_t>(k), bytes, 8);
  }
  return true;
}

}  // namespace mmeloc::recorder
