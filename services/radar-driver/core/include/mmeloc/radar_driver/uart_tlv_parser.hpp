#pragma once
// Streaming parser for the TI mmWave SDK 3.x out-of-box demo's UART data port: magic word,
// 40-byte frame header, then numTLVs type-length-value records, the packet padded to a multiple
// of 32 bytes. Bytes may arrive in chunks of any size; memory stays bounded by the largest packet
// allowed. Corrupt bytes are skipped until the next magic word, and every problem is reported as
// an error record with its stream byte offset for the caller to count and log.
//
// Standard library only (compiled standalone into the fuzz targets).

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <string>
#include <vector>

#include "mmeloc/radar_driver/radar_frame.hpp"

namespace mmeloc::radar_driver {

/// The eight magic bytes that open every packet (uint16 0x0102 0x0304 0x0506 0x0708, LE).
inline constexpr std::array<std::uint8_t, 8> kUartMagic = {0x02, 0x01, 0x04, 0x03,
                                                           0x06, 0x05, 0x08, 0x07};
inline constexpr std::size_t kUartHeaderBytes = 40;    ///< [byte] SDK 3.x frame header
inline constexpr std::size_t kUartTlvHeaderBytes = 8;  ///< [byte] uint32 type, uint32 length
inline constexpr std::size_t kUartPacketAlign = 32;    ///< [byte] totalPacketLen granularity

/// TLV types of the SDK 3.x out-of-box demo.
enum class UartTlvType : std::uint32_t {
  kDetectedPoints = 1,          ///< float x, y, z, velocity per point
  kRangeProfile = 2,            ///< uint16 Q9 log2 magnitude per range bin
  kNoiseProfile = 3,            ///< same form
  kAzimuthStaticHeatmap = 4,    ///< complex int16 (imaginary first)
  kRangeDopplerHeatmap = 5,     ///< uint16
  kStats = 6,                   ///< six uint32
  kDetectedPointsSideInfo = 7,  ///< int16 snr, int16 noise per point [0.1 dB]
  kAzimuthElevationHeatmap = 8,
  kTemperatureStats = 9,  ///< int32 valid, uint32 time, ten int16
};

/// What went wrong. UartParseError::frame_dropped tells whether the packet was lost.
enum class UartErrorKind : std::uint8_t {
  kGarbage = 0,         ///< bytes outside any packet, skipped while looking for the magic word
  kUnsupportedVersion,  ///< header version is not SDK 3.x (dropped; SDK 2.x used another format)
  kBadPacketLength,     ///< totalPacketLen below header + TLV headers, or above the limit (dropped)
  kTooManyPoints,       ///< numDetectedObj above the limit (dropped)
  kTooManyTlvs,         ///< numTLVs above the limit (dropped)
  kTruncatedPacket,     ///< a magic word starts inside the announced packet (dropped)
  kTlvPastPacket,       ///< a TLV header or payload runs past totalPacketLen (dropped)
  kTlvLengthMismatch,   ///< a TLV's length does not fit its type or numDetectedObj (points 1, 7:
                        ///< dropped; fixed-size 2, 3, 6, 9: that TLV skipped, frame kept)
  kDuplicateTlv,        ///< the same TLV type twice in one packet (dropped)
  kUnknownTlvType,      ///< a TLV type the SDK 3.x demo does not send (skipped, frame kept)
  kTrailingBytes,       ///< a full padding block or more after the last TLV (frame kept)
  kStreamEnd,           ///< the stream ended inside a packet (dropped)
};
inline constexpr std::size_t kUartErrorKindCount = 12;

/// Short stable name of an error kind ("garbage", "tlv-past-packet", ...).
const char* to_string(UartErrorKind kind);

/// One problem found in the stream.
struct UartParseError {
  UartErrorKind kind = UartErrorKind::kGarbage;
  std::uint64_t offset = 0;         ///< [byte] stream offset of the problem (first garbage byte,
                                    ///< the packet's magic word, or the offending TLV header)
  std::uint64_t packet_offset = 0;  ///< [byte] stream offset of the packet's magic word
                                    ///< (= offset for garbage)
  std::uint64_t length = 0;         ///< [byte] garbage run length, or bytes of the packet lost
  std::uint32_t frame_number = 0;   ///< header frameNumber when a header was read, else 0
  bool frame_dropped = false;       ///< the packet this error belongs to was not delivered
  std::string detail;               ///< one human-readable line, without the offset
};

/// Sanity limits: a header announcing more than this is treated as corrupt.
struct UartParserLimits {
  std::uint32_t max_packet_bytes = 64 * 1024;  ///< [byte] largest totalPacketLen accepted
  std::uint32_t max_points = 1000;             ///< largest numDetectedObj accepted
  std::uint32_t max_tlvs = 32;                 ///< largest numTLVs accepted
  bool carry_heatmaps = false;  ///< copy TLVs 4, 5, 8 into RadarFrame::heatmaps (else skipped)
};

/// Running totals since construction (or reset()).
struct UartParserStats {
  std::uint64_t bytes_in = 0;        ///< [byte] fed so far
  std::uint64_t frames = 0;          ///< delivered
  std::uint64_t frames_dropped = 0;  ///< packets lost to a dropping error
  std::uint64_t garbage_bytes = 0;   ///< [byte] skipped outside packets
  std::uint64_t errors = 0;          ///< error records emitted
  std::array<std::uint64_t, kUartErrorKindCount> errors_by_kind{};
  std::uint64_t frame_number_gaps = 0;    ///< frames missing between consecutive frame numbers
  std::uint64_t frame_number_resets = 0;  ///< frame number went backwards (sensor restarted)
  std::uint32_t tlv_types_seen = 0;       ///< bit t set when a TLV of type t (< 32) was delivered
};

/// Incremental parser. Feed bytes as they arrive; complete frames and errors are handed to the
/// callbacks from inside feed() / finish(), in stream order. The RadarFrame passed to the frame
/// callback is reused for the next packet: copy what must outlive the call.
class UartTlvParser {
 public:
  using FrameCallback = std::function<void(const RadarFrame&)>;
  using ErrorCallback = std::function<void(const UartParseError&)>;

  UartTlvParser(FrameCallback on_frame, ErrorCallback on_error, UartParserLimits limits = {});

  /// Consumes `bytes` (any size, any alignment with packet boundaries).
  void feed(std::span<const std::uint8_t> bytes);
  /// End of stream: reports a pending garbage run and a packet cut short (kStreamEnd).
  void finish();
  /// Forgets buffered bytes and statistics; the next byte has stream offset 0.
  void reset();

  const UartParserStats& stats() const { return stats_; }
  const UartParserLimits& limits() const { return limits_; }

 private:
  enum class State { kSeek, kHeader, kBody };
  struct Header {
    std::uint32_t version = 0, total_len = 0, platform = 0, frame_number = 0, time_cpu = 0;
    std::uint32_t num_obj = 0, num_tlvs = 0, sub_frame = 0;
  };

  void process();
  bool step_seek();
  bool step_header();
  bool step_body();
  void flush_garbage();
  void emit_error(UartErrorKind kind, std::uint64_t offset, std::uint64_t packet_offset,
                  std::uint64_t length, std::uint32_t frame_number, bool dropped,
                  std::string detail);
  /// Walks the TLVs of the complete packet at buf_[head_]; false if it must be dropped.
  bool decode_packet();
  void compact();
  std::uint64_t stream_offset(std::size_t buffer_index) const {
    return base_offset_ + buffer_index;
  }

  FrameCallback on_frame_;
  ErrorCallback on_error_;
  UartParserLimits limits_;
  UartParserStats stats_;

  std::vector<std::uint8_t> buf_;  ///< capacity fixed at construction
  std::size_t head_ = 0;           ///< first unconsumed byte in buf_
  std::size_t scan_from_ = 0;      ///< next buf_ index to check for a magic word inside a packet
  std::uint64_t base_offset_ = 0;  ///< stream offset of buf_[0]
  State state_ = State::kSeek;
  Header header_;

  std::uint64_t garbage_start_ = 0;  ///< stream offset of the pending garbage run
  std::uint64_t garbage_len_ = 0;    ///< [byte] pending garbage run (0: none)

  bool have_last_frame_number_ = false;
  std::uint32_t last_frame_number_ = 0;
  RadarFrame frame_;  ///< reused for every delivered packet
};

/// A whole capture parsed in one call (tools and tests).
struct UartCapture {
  std::vector<RadarFrame> frames;
  std::vector<UartParseError> errors;
  UartParserStats stats;
};
UartCapture parse_uart_capture(std::span<const std::uint8_t> bytes, UartParserLimits limits = {});

}  // namespace mmeloc::radar_driver
