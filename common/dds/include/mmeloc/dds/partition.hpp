#pragma once
// DDS partitions per landing pad: every pad's writers and readers live in partition "pad.<id>", so
// pads sharing one domain never see each other's samples; a reader in "pad.*" (recorder, monitor)
// matches the writers of every pad (Fast DDS matches partition names with fnmatch wildcards).

#include <string>
#include <string_view>

namespace mmeloc::dds {

inline constexpr std::string_view kPadPartitionPrefix = "pad.";
/// Partition of a reader that sees every pad.
inline constexpr std::string_view kAllPadsPartition = "pad.*";
/// Longest pad id (Header.pad_id is a string<16>).
inline constexpr std::size_t kPadIdMaxLength = 16;

/// True for 1..16 characters of [A-Za-z0-9_-]; no wildcard characters.
bool is_valid_pad_id(std::string_view pad_id);

/// "A" -> "pad.A". Throws std::invalid_argument naming the id if !is_valid_pad_id(pad_id).
std::string pad_partition(std::string_view pad_id);

}  // namespace mmeloc::dds
