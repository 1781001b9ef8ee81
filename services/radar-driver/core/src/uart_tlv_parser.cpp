#include "mmeloc/radar_driver/uart_tlv_parser.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <utility>

#include "byte_io.hpp"

namespace mmeloc::radar_driver {

using detail::load_f32;
using detail::load_i16;
using detail::load_i32;
using detail::load_u16;
using detail::load_u32;

namespace {

constexpr std::uint32_t kSdkMajor = 3;
constexpr std::size_t kPointBytes = 16;        // float x, y, z, velocity
constexpr std::size_t kSideInfoBytes = 4;      // int16 snr, int16 noise
constexpr std::size_t kStatsBytes = 24;        // six uint32
constexpr std::size_t kTemperatureBytes = 28;  // int32 valid, uint32 time, ten int16

// First index in [from, to) where a magic word starts with all 8 bytes inside [from, to + 7),
// or `to` if there is none. The caller guarantees buf has to + 7 readable bytes.
std::size_t find_magic(const std::uint8_t* buf, std::size_t from, std::size_t to) {
  while (from < to) {
    const void* hit = std::memchr(buf + from, kUartMagic[0], to - from);
    if (hit == nullptr) return to;
    const auto q = static_cast<std::size_t>(static_cast<const std::uint8_t*>(hit) - buf);
    if (std::memcmp(buf + q, kUartMagic.data(), kUartMagic.size()) == 0) return q;
    from = q + 1;
  }
  return to;
}

std::string num(std::uint64_t v) { return std::to_string(v); }

}  // namespace

const char* to_string(UartErrorKind kind) {
  switch (kind) {
    case UartErrorKind::kGarbage:
      return "garbage";
    case UartErrorKind::kUnsupportedVersion:
      return "unsupported-version";
    case UartErrorKind::kBadPacketLength:
      return "bad-packet-length";
    case UartErrorKind::kTooManyPoints:
      return "too-many-points";
    case UartErrorKind::kTooManyTlvs:
      return "too-many-tlvs";
    case UartErrorKind::kTruncatedPacket:
      return "truncated-packet";
    case UartErrorKind::kTlvPastPacket:
      return "tlv-past-packet";
    case UartErrorKind::kTlvLengthMismatch:
      return "tlv-length-mismatch";
    case UartErrorKind::kDuplicateTlv:
      return "duplicate-tlv";
    case UartErrorKind::kUnknownTlvType:
      return "unknown-tlv-type";
    case UartErrorKind::kTrailingBytes:
      return "trailing-bytes";
    case UartErrorKind::kStreamEnd:
      return "stream-end";
  }
  return "unknown";
}

UartTlvParser::UartTlvParser(FrameCallback on_frame, ErrorCallback on_error,
                             UartParserLimits limits)
    : on_frame_(std::move(on_frame)), on_error_(std::move(on_error)), limits_(limits) {
  // A header must fit, and the largest packet must fit whole once compacted to the front.
  limits_.max_packet_bytes = std::max<std::uint32_t>(limits_.max_packet_bytes,
                                                     static_cast<std::uint32_t>(kUartHeaderBytes));
  buf_.reserve(limits_.max_packet_bytes);
}

void UartTlvParser::reset() {
  buf_.clear();
  head_ = scan_from_ = 0;
  base_offset_ = 0;
  state_ = State::kSeek;
  garbage_start_ = garbage_len_ = 0;
  have_last_frame_number_ = false;
  last_frame_number_ = 0;
  stats_ = {};
}

void UartTlvParser::feed(std::span<const std::uint8_t> bytes) {
  stats_.bytes_in += bytes.size();
  while (!bytes.empty()) {
    std::size_t space = buf_.capacity() - buf_.size();
    if (space == 0) {
      compact();
      space = buf_.capacity() - buf_.size();
    }
    const std::size_t take = std::min(space, bytes.size());
    buf_.insert(buf_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(take));
    bytes = bytes.subspan(take);
    process();
  }
}

void UartTlvParser::compact() {
  if (head_ == 0) return;
  const std::size_t keep = buf_.size() - head_;
  std::memmove(buf_.data(), buf_.data() + head_, keep);
  buf_.resize(keep);
  base_offset_ += head_;
  scan_from_ -= std::min(scan_from_, head_);
  head_ = 0;
}

void UartTlvParser::finish() {
  process();
  const std::size_t left = buf_.size() - head_;
  if (state_ == State::kSeek) {
    if (left > 0) {
      if (garbage_len_ == 0) garbage_start_ = stream_offset(head_);
      garbage_len_ += left;
      stats_.garbage_bytes += left;
    }
    flush_garbage();
  } else {
    flush_garbage();
    const std::string what = state_ == State::kHeader
                                 ? "stream ended inside a frame header"
                                 : "stream ended " + num(header_.total_len - left) +
                                       " bytes short of totalPacketLen " + num(header_.total_len);
    emit_error(UartErrorKind::kStreamEnd, stream_offset(head_), stream_offset(head_), left,
               state_ == State::kBody ? header_.frame_number : 0, true, what);
    ++stats_.frames_dropped;
  }
  head_ = buf_.size();
  state_ = State::kSeek;
  compact();
}

void UartTlvParser::process() {
  for (;;) {
    bool progressed = false;
    switch (state_) {
      case State::kSeek:
        progressed = step_seek();
        break;
      case State::kHeader:
        progressed = step_header();
        break;
      case State::kBody:
        progressed = step_body();
        break;
    }
    if (!progressed) return;
  }
}

bool UartTlvParser::step_seek() {
  const std::size_t n = buf_.size();
  if (n - head_ < kUartMagic.size()) return false;
  const std::size_t last_start = n - kUartMagic.size() + 1;  // positions with 8 bytes available
  const std::size_t q = find_magic(buf_.data(), head_, last_start);
  const std::size_t skipped = q - head_;
  if (skipped > 0) {
    if (garbage_len_ == 0) garbage_start_ = stream_offset(head_);
    garbage_len_ += skipped;
    stats_.garbage_bytes += skipped;
  }
  head_ = q;
  if (q == last_start) return false;  // keep the last 7 bytes: they may begin a magic word
  flush_garbage();
  state_ = State::kHeader;
  return true;
}

void UartTlvParser::flush_garbage() {
  if (garbage_len_ == 0) return;
  emit_error(UartErrorKind::kGarbage, garbage_start_, garbage_start_, garbage_len_, 0, false,
             num(garbage_len_) + " bytes outside any packet skipped");
  garbage_len_ = 0;
}

bool UartTlvParser::step_header() {
  if (buf_.size() - head_ < kUartHeaderBytes) return false;
  const std::uint8_t* h = buf_.data() + head_;
  header_.version = load_u32(h + 8);
  header_.total_len = load_u32(h + 12);
  header_.platform = load_u32(h + 16);
  header_.frame_number = load_u32(h + 20);
  header_.time_cpu = load_u32(h + 24);
  header_.num_obj = load_u32(h + 28);
  header_.num_tlvs = load_u32(h + 32);
  header_.sub_frame = load_u32(h + 36);

  UartErrorKind kind{};
  std::string what;
  const std::uint64_t min_len =
      kUartHeaderBytes + static_cast<std::uint64_t>(header_.num_tlvs) * kUartTlvHeaderBytes;
  if ((header_.version >> 24) != kSdkMajor) {
    kind = UartErrorKind::kUnsupportedVersion;
    what = "version " + format_sdk_version(header_.version) + " is not an SDK 3.x header";
  } else if (header_.num_tlvs > limits_.max_tlvs) {
    kind = UartErrorKind::kTooManyTlvs;
    what = "numTLVs " + num(header_.num_tlvs) + " above the limit " + num(limits_.max_tlvs);
  } else if (header_.num_obj > limits_.max_points) {
    kind = UartErrorKind::kTooManyPoints;
    what = "numDetectedObj " + num(header_.num_obj) + " above the limit " + num(limits_.max_points);
  } else if (header_.total_len < min_len || header_.total_len > limits_.max_packet_bytes) {
    kind = UartErrorKind::kBadPacketLength;
    what = "totalPacketLen " + num(header_.total_len) + " outside [" + num(min_len) + ", " +
           num(limits_.max_packet_bytes) + "]";
  } else {
    state_ = State::kBody;
    scan_from_ = head_ + kUartMagic.size();
    return true;
  }
  emit_error(kind, stream_offset(head_), stream_offset(head_), kUartHeaderBytes,
             header_.frame_number, true, what);
  ++stats_.frames_dropped;
  // The length cannot be trusted: skip the magic word and look for the next one.
  head_ += kUartMagic.size();
  state_ = State::kSeek;
  return true;
}

bool UartTlvParser::step_body() {
  const std::size_t n = buf_.size();
  const std::size_t end = head_ + header_.total_len;
  // A magic word wholly inside the announced packet means this packet was cut short and the next
  // one began early: checked as bytes arrive, so the next packet is not held back.
  const std::size_t limit = std::min(end, n);
  if (limit >= scan_from_ + kUartMagic.size()) {
    const std::size_t to = limit - kUartMagic.size() + 1;
    const std::size_t q = find_magic(buf_.data(), scan_from_, to);
    if (q != to) {
      emit_error(UartErrorKind::kTruncatedPacket, stream_offset(head_), stream_offset(head_),
                 q - head_, header_.frame_number, true,
                 "next magic word " + num(q - head_) + " bytes into a packet of totalPacketLen " +
                     num(header_.total_len));
      ++stats_.frames_dropped;
      head_ = q;
      state_ = State::kHeader;
      return true;
    }
    scan_from_ = to;
  }
  if (n < end) return false;
  if (!decode_packet()) ++stats_.frames_dropped;
  head_ = end;
  state_ = State::kSeek;
  return true;
}

void UartTlvParser::emit_error(UartErrorKind kind, std::uint64_t offset,
                               std::uint64_t packet_offset, std::uint64_t length,
                               std::uint32_t frame_number, bool dropped, std::string detail) {
  ++stats_.errors;
  ++stats_.errors_by_kind[static_cast<std::size_t>(kind)];
  if (!on_error_) return;
  UartParseError e;
  e.kind = kind;
  e.offset = offset;
  e.packet_offset = packet_offset;
  e.length = length;
  e.frame_number = frame_number;
  e.frame_dropped = dropped;
  e.detail = std::move(detail);
  on_error_(e);
}

bool UartTlvParser::decode_packet() {
  const std::uint8_t* pk = buf_.data() + head_;
  const std::uint64_t pkt_off = stream_offset(head_);
  const std::size_t total = header_.total_len;
  const Header& h = header_;

  struct Span {
    bool present = false;
    std::size_t offset = 0;  // payload offset in the packet
    std::size_t length = 0;
  };
  std::array<Span, 10> tlv{};  // indexed by type 1..9

  auto fail = [&](UartErrorKind kind, std::size_t at, std::string what) {
    emit_error(kind, pkt_off + at, pkt_off, total, h.frame_number, true,
               "frame " + num(h.frame_number) + ": " + what);
    return false;
  };
  auto warn = [&](UartErrorKind kind, std::size_t at, std::string what) {
    emit_error(kind, pkt_off + at, pkt_off, 0, h.frame_number, false,
               "frame " + num(h.frame_number) + ": " + what);
  };

  frame_.clear();
  std::size_t off = kUartHeaderBytes;
  for (std::uint32_t i = 0; i < h.num_tlvs; ++i) {
    if (total - off < kUartTlvHeaderBytes) {
      return fail(UartErrorKind::kTlvPastPacket, off,
                  "TLV " + num(i) + " header at packet byte " + num(off) +
                      " runs past totalPacketLen " + num(total));
    }
    const std::uint32_t type = load_u32(pk + off);
    const std::uint32_t len = load_u32(pk + off + 4);
    const std::size_t payload = off + kUartTlvHeaderBytes;
    if (len > total - payload) {
      return fail(UartErrorKind::kTlvPastPacket, off,
                  "TLV type " + num(type) + " length " + num(len) + " at packet byte " + num(off) +
                      " runs past totalPacketLen " + num(total));
    }
    if (type >= 1 && type <= 9) {
      Span& s = tlv[type];
      if (s.present) {
        return fail(UartErrorKind::kDuplicateTlv, off, "TLV type " + num(type) + " repeated");
      }
      s = {true, payload, len};
    } else {
      warn(UartErrorKind::kUnknownTlvType, off,
           "TLV type " + num(type) + " (" + num(len) + " bytes) skipped");
    }
    frame_.tlv_types.push_back(type);
    off = payload + len;
  }

  // Points and their side info must agree with numDetectedObj: anything else means the point
  // list cannot be trusted. (An empty type-1 TLV with no points is what real sensors send.)
  const Span& pts = tlv[1];
  const Span& side = tlv[7];
  if (pts.present && pts.length != kPointBytes * h.num_obj) {
    return fail(
        UartErrorKind::kTlvLengthMismatch, pts.offset - kUartTlvHeaderBytes,
        "point TLV length " + num(pts.length) + " != 16 x numDetectedObj " + num(h.num_obj));
  }
  if (side.present && side.length != kSideInfoBytes * h.num_obj) {
    return fail(
        UartErrorKind::kTlvLengthMismatch, side.offset - kUartTlvHeaderBytes,
        "side-info TLV length " + num(side.length) + " != 4 x numDetectedObj " + num(h.num_obj));
  }
  if (total - off >= kUartPacketAlign) {
    warn(UartErrorKind::kTrailingBytes, off,
         num(total - off) + " bytes after the last TLV (more than padding)");
  }

  frame_.frame_number = h.frame_number;
  frame_.sub_frame_number = h.sub_frame;
  frame_.platform = h.platform;
  frame_.sdk_version = h.version;
  frame_.time_cpu_cycles = h.time_cpu;
  frame_.num_detected_obj = h.num_obj;
  frame_.packet_bytes = h.total_len;

  if (pts.present) {
    frame_.points.resize(h.num_obj);
    for (std::uint32_t k = 0; k < h.num_obj; ++k) {
      const std::uint8_t* p = pk + pts.offset + kPointBytes * k;
      RadarPoint& out = frame_.points[k];
      const TiSensorPoint p_S{load_f32(p), load_f32(p + 4), load_f32(p + 8)};
      ti_sensor_to_radar(p_S, out);
      out.range = std::sqrt(p_S.x * p_S.x + p_S.y * p_S.y + p_S.z * p_S.z);
      out.doppler = load_f32(p + 12);
      if (side.present) {
        const std::uint8_t* s = pk + side.offset + kSideInfoBytes * k;
        out.snr_db = 0.1f * static_cast<float>(load_i16(s));
        out.noise_db = 0.1f * static_cast<float>(load_i16(s + 2));
      }
    }
  }
  auto read_profile = [&](const Span& s, std::vector<std::uint16_t>& out, const char* name) {
    if (!s.present) return;
    if (s.length % 2 != 0) {
      warn(UartErrorKind::kTlvLengthMismatch, s.offset - kUartTlvHeaderBytes,
           std::string(name) + " TLV length " + num(s.length) + " is odd; skipped");
      return;
    }
    out.resize(s.length / 2);
    for (std::size_t k = 0; k < out.size(); ++k) out[k] = load_u16(pk + s.offset + 2 * k);
  };
  read_profile(tlv[2], frame_.range_profile_q9, "range-profile");
  read_profile(tlv[3], frame_.noise_profile_q9, "noise-profile");
  if (const Span& s = tlv[6]; s.present) {
    if (s.length != kStatsBytes) {
      warn(UartErrorKind::kTlvLengthMismatch, s.offset - kUartTlvHeaderBytes,
           "stats TLV length " + num(s.length) + " != 24; skipped");
    } else {
      const std::uint8_t* p = pk + s.offset;
      frame_.stats = RadarStats{load_u32(p),      load_u32(p + 4),  load_u32(p + 8),
                                load_u32(p + 12), load_u32(p + 16), load_u32(p + 20)};
    }
  }
  if (const Span& s = tlv[9]; s.present) {
    if (s.length != kTemperatureBytes) {
      warn(UartErrorKind::kTlvLengthMismatch, s.offset - kUartTlvHeaderBytes,
           "temperature TLV length " + num(s.length) + " != 28; skipped");
    } else {
      const std::uint8_t* p = pk + s.offset;
      RadarTemperature t;
      t.report_valid = load_i32(p);
      t.time_ms = load_u32(p + 4);
      for (std::size_t k = 0; k < t.sensors_degc.size(); ++k) {
        t.sensors_degc[k] = load_i16(p + 8 + 2 * k);
      }
      frame_.temperature = t;
    }
  }
  if (limits_.carry_heatmaps) {
    for (std::uint32_t type : {4u, 5u, 8u}) {
      const Span& s = tlv[type];
      if (!s.present) continue;
      RawTlv& raw = frame_.heatmaps.emplace_back();
      raw.type = type;
      raw.payload.assign(pk + s.offset, pk + s.offset + s.length);
    }
  }

  if (have_last_frame_number_) {
    if (h.frame_number > last_frame_number_) {
      stats_.frame_number_gaps += h.frame_number - last_frame_number_ - 1;
    } else {
      ++stats_.frame_number_resets;
    }
  }
  have_last_frame_number_ = true;
  last_frame_number_ = h.frame_number;
  for (std::uint32_t type : frame_.tlv_types) {
    if (type < 32) stats_.tlv_types_seen |= 1u << type;
  }
  ++stats_.frames;
  if (on_frame_) on_frame_(frame_);
  return true;
}

UartCapture parse_uart_capture(std::span<const std::uint8_t> bytes, UartParserLimits limits) {
  UartCapture capture;
  UartTlvParser parser([&](const RadarFrame& f) { capture.frames.push_back(f); },
                       [&](const UartParseError& e) { capture.errors.push_back(e); }, limits);
  parser.feed(bytes);
  parser.finish();
  capture.stats = parser.stats();
  return capture;
}

}  // namespace mmeloc::radar_driver
