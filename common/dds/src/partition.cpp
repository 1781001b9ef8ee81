#include <mmeloc/msg/Header.h>

#include <algorithm>
#include <mmeloc/dds/partition.hpp>
#include <stdexcept>
#include <type_traits>

namespace mmeloc::dds {

static_assert(kPadIdMaxLength == mmeloc::msg::PAD_ID_MAX_LENGTH &&
                  std::remove_cvref_t<decltype(mmeloc::msg::Header().pad_id())>::max_size ==
                      kPadIdMaxLength,
              "pad id bound differs from Header.idl");

bool is_valid_pad_id(std::string_view pad_id) {
  if (pad_id.empty() || pad_id.size() > kPadIdMaxLength) {
    return false;
  }
  return std::all_of(pad_id.begin(), pad_id.end(), [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-';
  });
}

std::string pad_partition(std::string_view pad_id) {
  if (!is_valid_pad_id(pad_id)) {
    throw std::invalid_argument("pad id '" + std::string(pad_id) +
                                "' is not 1..16 characters of [A-Za-z0-9_-]");
  }
  return std::string(kPadPartitionPrefix) + std::string(pad_id);
}

}  // namespace mmeloc::dds
