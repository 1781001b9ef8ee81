#pragma once
// Any mmE-Loc topic as CSV: a recorded sample decoded with its generated (fastddsgen) type and
// flattened into columns named after the IDL members.
//
//   scalars            one column each: `track_id`, `header.stamp_ns`, `info.max_range`
//   fixed arrays       one column per element: `p_W[0]`, `p_W[1]`, `p_W[2]`
//   enums              the enumerator's name: `LOCATION_TRACKING`
//   sequences of structs or packed events, the message's "payload" (EventPacket.events,
//                      RadarScan.points, ObjectTrackArray.tracks): one row per element, the
//                      message's own columns repeated, the element's columns prefixed with the
//                      member name (`events.x`, `points.snr`) and its position (`events.index`);
//                      a message with no element gives one row with those columns empty
//   bounded sequences of scalars (GroundTruth.rotor_phase, at most 8): `rotor_phase.count` and
//                      one column per possible element, empty beyond the count
//   ServiceHealth's lists (inputs, outputs, counters): one row per report, each list as one
//                      column of `;`-separated items (`topic|rate_hz|count|drops`, `name=value`)
//
// Numbers are printed exactly: integers in full, floating point in the shortest form that reads
// back to the same value.

#include <cstdint>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace mmeloc::recorder_node {

struct CsvRows {
  std::vector<std::string> columns;             ///< the type's columns (same for every sample)
  std::vector<std::vector<std::string>> rows;   ///< one or more rows of this sample
};

/// Decodes `cdr` (payload with its encapsulation header) as `type_name` (e.g.
/// "mmeloc::msg::EventPacket") and flattens it. False for an unknown type or a payload that does
/// not decode.
bool csv_rows(std::string_view type_name, std::span<const std::uint8_t> cdr, CsvRows& out);

}  // namespace mmeloc::recorder_node
