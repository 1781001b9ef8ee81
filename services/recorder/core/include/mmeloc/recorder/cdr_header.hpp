#pragma once
// The mmE-Loc Header read straight from a serialised sample: every message type starts with
// `Header _header` (idl/Header.idl), so its fields sit at the start of every CDR payload whatever
// the type. Used to learn the pad of a sample and for the generic CSV export.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace mmeloc::recorder {

struct HeaderFields {
  std::string pad_id;
  std::string frame_id;
  std::int64_t stamp_ns = 0;  ///< [ns] sensor time, pad clock
  std::uint64_t seq = 0;
  std::int64_t t_source_complete_ns = 0;
  std::int64_t t_driver_out_ns = 0;
  std::int64_t t_tracker_in_ns = 0;
  std::int64_t t_tracker_out_ns = 0;
  std::int64_t t_optimizer_in_ns = 0;
  std::int64_t t_optimizer_out_ns = 0;
};

/// Decodes the Header of a CDR payload (4-byte encapsulation header first, little or big endian,
/// plain CDR alignment relative to the end of the encapsulation header). nullopt when the payload
/// is too short or malformed.
std::optional<HeaderFields> decode_header(std::span<const std::uint8_t> cdr);

/// Only Header.pad_id, as a view into `cdr` (no allocation; the recorder does this per sample).
std::optional<std::string_view> decode_pad_id(std::span<const std::uint8_t> cdr);

/// Replay standing in for the drivers (`replay --restamp`): sets the stage stamps of the Header
/// in place to those of a sample a driver hands to DDS at `now_ns` (host CLOCK_MONOTONIC):
/// t_source_complete_ns = t_driver_out_ns = now_ns, every later stage 0, so that the pipeline's
/// latency downstream of the replay is measured as for live data. The sensor time `stamp_ns` is
/// kept. False (nothing changed) when the payload does not hold a Header.
bool restamp_stages(std::span<std::uint8_t> cdr, std::int64_t now_ns);

}  // namespace mmeloc::recorder
