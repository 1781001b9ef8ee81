#pragma once
// MAVLink framing (v2, and v1 on receive), written from the specification:
// mavlink.io/en/guide/serialization.html ("Packet Format", "Payload truncation", "CRC_EXTRA").
//
// MAVLink 2 frame, all multi-byte values little-endian:
//   [0] 0xFD  [1] len  [2] incompat_flags  [3] compat_flags  [4] seq  [5] sysid  [6] compid
//   [7..9] msgid (24 bit)  [10..10+len) payload  [+2] checksum  [+13] signature if incompat & 0x01
// The checksum is CRC-16/MCRF4XX over bytes [1, 10+len) followed by the message's CRC_EXTRA byte.
// The sender removes trailing zero bytes of the payload (never the first byte); the receiver
// zero-fills the payload back to the message's full length before reading fields.
// MAVLink 1 frame (received only): [0] 0xFE [1] len [2] seq [3] sysid [4] compid [5] msgid,
// payload, checksum over [1, 6+len) + CRC_EXTRA.

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace mmeloc::flight_link {

inline constexpr std::uint8_t kStxV2 = 0xFD;
inline constexpr std::uint8_t kStxV1 = 0xFE;
inline constexpr std::size_t kHeaderLenV2 = 10;
inline constexpr std::size_t kHeaderLenV1 = 6;
inline constexpr std::size_t kChecksumLen = 2;
inline constexpr std::size_t kSignatureLen = 13;
inline constexpr std::uint8_t kIncompatSigned = 0x01;  ///< the only incompat flag defined
inline constexpr std::size_t kMaxPayloadLen = 255;
/// Largest frame on the wire: header + 255 payload bytes + checksum + signature.
inline constexpr std::size_t kMaxFrameLen =
    kHeaderLenV2 + kMaxPayloadLen + kChecksumLen + kSignatureLen;

/// What a message id needs for framing: CRC_EXTRA and payload lengths.
struct MessageInfo {
  std::uint32_t id = 0;
  std::uint8_t crc_extra = 0;
  std::uint8_t base_len = 0;  ///< [B] payload of the fields before any extension (MAVLink 1 size)
  std::uint8_t full_len = 0;  ///< [B] payload with every extension field
  const char* name = "";
};

/// One received, checksum-verified frame. `payload` is zero-filled beyond `payload_len` up to the
/// message's full length, so fields can be read whatever the sender truncated.
struct Frame {
  std::uint8_t version = 2;  ///< 1 or 2
  std::uint8_t incompat_flags = 0;
  std::uint8_t compat_flags = 0;
  std::uint8_t seq = 0;
  std::uint8_t sysid = 0;
  std::uint8_t compid = 0;
  std::uint32_t msgid = 0;
  std::uint8_t payload_len = 0;  ///< [B] as received (after the sender's truncation)
  bool signed_frame = false;     ///< carried a signature (not verified: no key is configured)
  const MessageInfo* info = nullptr;
  std::array<std::uint8_t, kMaxPayloadLen> payload{};
};

/// Frames delivered and input skipped, since construction.
struct ParserCounters {
  std::uint64_t frames = 0;            ///< frames delivered (checksum good, message known)
  std::uint64_t v1_frames = 0;         ///< of which MAVLink 1
  std::uint64_t signed_frames = 0;     ///< of which signed (signature not checked)
  std::uint64_t bytes_skipped = 0;     ///< [B] bytes outside every delivered frame
  std::uint64_t crc_errors = 0;        ///< complete candidate frames whose checksum was wrong
  std::uint64_t truncated = 0;         ///< frames cut short (the next frame starts inside them, or
                                       ///< the datagram ended)
  std::uint64_t unknown_messages = 0;  ///< frames of a message id this link does not know (skipped)
  std::uint64_t bad_flags = 0;         ///< MAVLink 2 frames with an incompat flag we do not know
  std::uint64_t skipped_total() const {
    return crc_errors + truncated + unknown_messages + bad_flags;
  }
};

/// Finds the MessageInfo of a message id, nullptr when unknown.
using MessageLookup = std::function<const MessageInfo*(std::uint32_t)>;

/// Byte-stream parser with resynchronisation. Feed it whatever arrived (serial reads, UDP
/// datagrams); it calls back once per good frame. A candidate start byte whose frame fails
/// (checksum, unknown flags) is dropped alone and scanning resumes at the next byte, so a good
/// frame that starts inside a corrupt or cut-short one is still found. A corrupt region is counted
/// once: as `truncated` if a good frame starts inside it, otherwise as a CRC error. A frame of an
/// unknown message id cannot be checked (no CRC_EXTRA): it is counted as unknown and skipped, and
/// scanning resumes inside it too (if a good frame starts there, it was cut short and counts as
/// truncated instead), so a stray start byte can never swallow the good frames after it. An
/// incomplete candidate does not hold back a complete good frame that follows it in the input.
/// Memory is bounded by two maximum frames.
class Parser {
 public:
  using Callback = std::function<void(const Frame&)>;
  explicit Parser(MessageLookup lookup);

  /// Consumes `bytes`, calling `on_frame` for every complete good frame.
  void feed(std::span<const std::uint8_t> bytes, const Callback& on_frame);
  /// End of a datagram (UDP): what is left cannot be completed; it is counted (`truncated`) and
  /// dropped after any good frame still inside it is delivered.
  void flush(const Callback& on_frame);

  const ParserCounters& counters() const { return counters_; }
  std::size_t pending_bytes() const { return buffer_.size(); }

 private:
  void process(bool at_end, const Callback& on_frame);
  /// Length of the complete, checksum-good frame of a known message at buffer_[q], else 0.
  std::size_t good_frame_at(std::size_t q) const;
  /// True when such a frame starts somewhere after buffer_[pos].
  bool good_frame_after(std::size_t pos) const;
  enum class Failure { Crc, Truncated, Unknown };
  void fail_candidate(std::uint64_t region_end, Failure kind);

  MessageLookup lookup_;
  std::vector<std::uint8_t> buffer_;
  std::uint64_t buffer_offset_ = 0;      // stream offset of buffer_[0]
  std::uint64_t failed_region_end_ = 0;  // stream offset just past the last failed candidate
  Failure failed_kind_ = Failure::Crc;   // how that region was counted
  ParserCounters counters_;
  Frame frame_;
};

/// MAVLink 2 frame writer for one component: keeps the sequence number.
class Encoder {
 public:
  Encoder(std::uint8_t sysid, std::uint8_t compid) : sysid_(sysid), compid_(compid) {}

  /// Appends one frame of message `info` with `payload` (the message's full-length payload;
  /// trailing zeros are truncated here) to `out`. Returns the frame's length.
  std::size_t encode(const MessageInfo& info, std::span<const std::uint8_t> payload,
                     std::vector<std::uint8_t>& out);

  std::uint8_t next_seq() const { return seq_; }
  std::uint8_t sysid() const { return sysid_; }
  std::uint8_t compid() const { return compid_; }

 private:
  std::uint8_t sysid_;
  std::uint8_t compid_;
  std::uint8_t seq_ = 0;
};

/// Payload length after MAVLink 2 truncation: trailing zero bytes removed, at least one kept.
std::size_t truncated_length(std::span<const std::uint8_t> payload);

/// [B] on the wire for a MAVLink 2 frame with a `payload_len`-byte payload (unsigned).
constexpr std::size_t frame_length_v2(std::size_t payload_len) {
  return kHeaderLenV2 + payload_len + kChecksumLen;
}

}  // namespace mmeloc::flight_link
