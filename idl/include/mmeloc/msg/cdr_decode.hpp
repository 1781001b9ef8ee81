#pragma once
/// @file
/// Decoding one serialised sample (CDR payload with its 4-byte encapsulation header, as recorded)
/// into its generated type, for the tools that read recordings. The encapsulation header says
/// the byte order; the generated type support reads it.

#include <cstdint>
#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>
#include <span>

namespace mmeloc::msg {

/// True when `bytes` decode as `PubSubType::type` into `sample`; false for a payload that is
/// too short, truncated or not of that type (never throws).
template <class PubSubType>
bool decode_cdr(std::span<const std::uint8_t> bytes, typename PubSubType::type& sample) {
  if (bytes.size() < 4) return false;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  payload.encapsulation = bytes[1] == 1 ? CDR_LE : CDR_BE;
  PubSubType type;
  try {
    return type.deserialize(&payload, &sample);
  } catch (...) {
    return false;
  }
}

}  // namespace mmeloc::msg
