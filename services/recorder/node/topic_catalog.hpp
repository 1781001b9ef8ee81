#pragma once
// The recorder's view of the mmE-Loc topics: for each topic its type, the self-contained IDL text,
// the QoS profiles, and typed helpers that work on serialised samples (RawSample), so that samples
// are recorded and replayed byte for byte without being decoded.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "mmeloc/dds/participant.hpp"
#include "mmeloc/recorder/trajectory.hpp"

namespace mmeloc::recorder_node {

/// One serialised sample: the CDR payload with its 4-byte encapsulation header.
struct RawSample {
  /// `mutable`: a reader's callback is handed its (reused) sample as const, and the recorder moves
  /// the buffer out into its queue, leaving a recycled one with capacity in its place; the type
  /// support refills it with the next sample. One copy and no allocation per sample.
  mutable std::vector<std::uint8_t> bytes;
};

struct TopicKind {
  std::string topic;           ///< DDS topic name
  std::string type_name;       ///< e.g. "mmeloc::msg::DroneLocation"
  std::string idl;             ///< IDL text defining type_name, without #include
  std::string writer_profile;  ///< QoS profile of the topic's publishers (and of replay)
  std::string reader_profile;  ///< the recorder's reader profile

  std::function<dds::Reader<RawSample>(dds::Participant&, std::string_view partition,
                                       dds::Reader<RawSample>::Callback)>
      make_reader;
  std::function<dds::Writer<RawSample>(dds::Participant&, std::string_view partition)> make_writer;
  /// Rewrites Header.pad_id inside a serialised sample (decode, set, encode). False if it does
  /// not decode.
  std::function<bool(std::vector<std::uint8_t>&, const std::string& pad)> remap_pad;
  /// Pose of a trajectory topic (DroneLocation, GroundTruth); nullopt for other topics or a
  /// sample that does not decode.
  std::function<std::optional<recorder::PoseStamped>(const std::vector<std::uint8_t>&)> pose;
  /// Columns and values of the trajectory CSV (empty for topics without a trajectory).
  std::vector<std::string> trajectory_columns;
  std::function<std::vector<std::string>(const std::vector<std::uint8_t>&)> trajectory_row;
};

/// Every mmE-Loc topic (topics::kAll order).
const std::vector<TopicKind>& catalog();
/// The kind of `topic`, or nullptr.
const TopicKind* find_kind(std::string_view topic);
/// Header.idl followed by the IDL of `stem` (idl/<stem>.idl), #include lines removed.
std::string self_contained_idl(std::string_view stem);
/// The embedded text of idl/<stem>.idl (generated at configure time).
std::string idl_file_text(std::string_view stem);

}  // namespace mmeloc::recorder_node
