#include "mmeloc/flight_link/mavlink.hpp"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "mmeloc/flight_link/crc.hpp"

namespace mmeloc::flight_link {

Parser::Parser(MessageLookup lookup) : lookup_(std::move(lookup)) {
  if (!lookup_) throw std::invalid_argument("Parser: empty message lookup");
  buffer_.reserve(2 * kMaxFrameLen);
}

void Parser::feed(std::span<const std::uint8_t> bytes, const Callback& on_frame) {
  // Append in chunks so that the buffer never holds more than about two maximum frames: a flood
  // of garbage is scanned and dropped as it comes.
  while (!bytes.empty()) {
    const std::size_t room = 2 * kMaxFrameLen - std::min(buffer_.size(), 2 * kMaxFrameLen);
    const std::size_t n = std::max<std::size_t>(1, std::min(room, bytes.size()));
    buffer_.insert(buffer_.end(), bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
    bytes = bytes.subspan(n);
    process(false, on_frame);
  }
}

void Parser::flush(const Callback& on_frame) { process(true, on_frame); }

void Parser::fail_candidate(std::uint64_t region_end, Failure kind) {
  switch (kind) {
    case Failure::Crc:
      ++counters_.crc_errors;
      break;
    case Failure::Truncated:
      ++counters_.truncated;
      break;
    case Failure::Unknown:
      ++counters_.unknown_messages;
      break;
  }
  failed_kind_ = kind;
  failed_region_end_ = std::max(failed_region_end_, region_end);
}

std::size_t Parser::good_frame_at(std::size_t q) const {
  const std::size_t size = buffer_.size();
  const std::uint8_t stx = buffer_[q];
  if (stx != kStxV2 && stx != kStxV1) return 0;
  const bool v2 = stx == kStxV2;
  const std::size_t header_len = v2 ? kHeaderLenV2 : kHeaderLenV1;
  if (size - q < header_len) return 0;
  const std::uint8_t* p = buffer_.data() + q;
  const std::size_t len = p[1];
  const std::uint8_t incompat = v2 ? p[2] : 0;
  if ((incompat & ~kIncompatSigned) != 0) return 0;
  const std::size_t total =
      header_len + len + kChecksumLen + ((incompat & kIncompatSigned) != 0 ? kSignatureLen : 0);
  if (size - q < total) return 0;
  const std::uint32_t msgid =
      v2 ? (static_cast<std::uint32_t>(p[7]) | static_cast<std::uint32_t>(p[8]) << 8 |
            static_cast<std::uint32_t>(p[9]) << 16)
         : p[5];
  const MessageInfo* info = lookup_(msgid);
  if (info == nullptr) return 0;
  std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(p + 1, header_len - 1 + len));
  crc = crc_accumulate(info->crc_extra, crc);
  const std::uint16_t wire_crc = static_cast<std::uint16_t>(
      p[header_len + len] | static_cast<std::uint16_t>(p[header_len + len + 1]) << 8);
  return crc == wire_crc ? total : 0;
}

bool Parser::good_frame_after(std::size_t pos) const {
  for (std::size_t q = pos + 1; q < buffer_.size(); ++q) {
    if (good_frame_at(q) != 0) return true;
  }
  return false;
}

void Parser::process(bool at_end, const Callback& on_frame) {
  std::size_t pos = 0;
  const std::size_t size = buffer_.size();
  auto drop_byte = [&] {
    ++counters_.bytes_skipped;
    ++pos;
  };
  while (pos < size) {
    const std::uint8_t stx = buffer_[pos];
    if (stx != kStxV2 && stx != kStxV1) {
      drop_byte();
      continue;
    }
    const bool v2 = stx == kStxV2;
    const std::size_t header_len = v2 ? kHeaderLenV2 : kHeaderLenV1;
    const std::size_t avail = size - pos;
    const std::uint64_t stream_pos = buffer_offset_ + pos;
    const bool inside_failed = stream_pos < failed_region_end_;
    // An incomplete candidate waits for more input, unless a complete good frame already starts
    // after it: then it was cut short (or a stray start byte), and waiting would only delay the
    // good frame.
    if (avail < header_len) {
      if (!at_end && !good_frame_after(pos)) break;
      if (!inside_failed) fail_candidate(stream_pos + avail, Failure::Truncated);
      drop_byte();
      continue;
    }
    const std::size_t len = buffer_[pos + 1];
    const std::uint8_t incompat = v2 ? buffer_[pos + 2] : 0;
    if ((incompat & ~kIncompatSigned) != 0) {
      // A flag we cannot honour: the specification says to drop the frame. Only the start byte
      // is dropped, as a garbage 0xFD looks the same.
      if (!inside_failed) ++counters_.bad_flags;
      drop_byte();
      continue;
    }
    const bool is_signed = (incompat & kIncompatSigned) != 0;
    const std::size_t total = header_len + len + kChecksumLen + (is_signed ? kSignatureLen : 0);
    if (avail < total) {
      if (!at_end && !good_frame_after(pos)) break;
      if (!inside_failed) fail_candidate(stream_pos + total, Failure::Truncated);
      drop_byte();
      continue;
    }
    const std::uint8_t* p = buffer_.data() + pos;
    const std::uint32_t msgid =
        v2 ? (static_cast<std::uint32_t>(p[7]) | static_cast<std::uint32_t>(p[8]) << 8 |
              static_cast<std::uint32_t>(p[9]) << 16)
           : p[5];
    const MessageInfo* info = lookup_(msgid);
    if (info == nullptr) {
      // Cannot be checked (no CRC_EXTRA). Counted as an unknown message, but scanning resumes
      // at the next byte: if a good frame starts inside it, it was garbage after all.
      if (!inside_failed) fail_candidate(stream_pos + total, Failure::Unknown);
      drop_byte();
      continue;
    }
    std::uint16_t crc = crc_accumulate(std::span<const std::uint8_t>(p + 1, header_len - 1 + len));
    crc = crc_accumulate(info->crc_extra, crc);
    const std::uint16_t wire_crc = static_cast<std::uint16_t>(
        p[header_len + len] | static_cast<std::uint16_t>(p[header_len + len + 1]) << 8);
    if (crc != wire_crc) {
      if (!inside_failed) fail_candidate(stream_pos + total, Failure::Crc);
      drop_byte();
      continue;
    }
    // A good frame. If it starts inside an earlier failed candidate, that one was cut short.
    if (inside_failed && failed_kind_ == Failure::Crc) {
      --counters_.crc_errors;
      ++counters_.truncated;
    } else if (inside_failed && failed_kind_ == Failure::Unknown) {
      --counters_.unknown_messages;
      ++counters_.truncated;
    }
    failed_region_end_ = 0;

    frame_.version = v2 ? 2 : 1;
    frame_.incompat_flags = incompat;
    frame_.compat_flags = v2 ? p[3] : 0;
    frame_.seq = v2 ? p[4] : p[2];
    frame_.sysid = v2 ? p[5] : p[3];
    frame_.compid = v2 ? p[6] : p[4];
    frame_.msgid = msgid;
    frame_.payload_len = static_cast<std::uint8_t>(len);
    frame_.signed_frame = is_signed;
    frame_.info = info;
    std::copy(p + header_len, p + header_len + len, frame_.payload.begin());
    std::fill(frame_.payload.begin() + static_cast<std::ptrdiff_t>(len), frame_.payload.end(), 0);
    ++counters_.frames;
    if (!v2) ++counters_.v1_frames;
    if (is_signed) ++counters_.signed_frames;
    pos += total;
    on_frame(frame_);
  }
  buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(pos));
  buffer_offset_ += pos;
  if (at_end) failed_region_end_ = 0;
}

std::size_t truncated_length(std::span<const std::uint8_t> payload) {
  std::size_t n = payload.size();
  while (n > 1 && payload[n - 1] == 0) --n;
  return n;
}

std::size_t Encoder::encode(const MessageInfo& info, std::span<const std::uint8_t> payload,
                            std::vector<std::uint8_t>& out) {
  if (payload.size() != info.full_len) {
    throw std::invalid_argument(std::string("Encoder: payload of ") + info.name + " has " +
                                std::to_string(payload.size()) + " bytes, expected " +
                                std::to_string(info.full_len));
  }
  const std::size_t len = truncated_length(payload);
  const std::size_t start = out.size();
  out.push_back(kStxV2);
  out.push_back(static_cast<std::uint8_t>(len));
  out.push_back(0);  // incompat_flags: unsigned
  out.push_back(0);  // compat_flags
  out.push_back(seq_++);
  out.push_back(sysid_);
  out.push_back(compid_);
  out.push_back(static_cast<std::uint8_t>(info.id & 0xFF));
  out.push_back(static_cast<std::uint8_t>((info.id >> 8) & 0xFF));
  out.push_back(static_cast<std::uint8_t>((info.id >> 16) & 0xFF));
  out.insert(out.end(), payload.begin(), payload.begin() + static_cast<std::ptrdiff_t>(len));
  std::uint16_t crc =
      crc_accumulate(std::span<const std::uint8_t>(out.data() + start + 1, kHeaderLenV2 - 1 + len));
  crc = crc_accumulate(info.crc_extra, crc);
  out.push_back(static_cast<std::uint8_t>(crc & 0xFF));
  out.push_back(static_cast<std::uint8_t>(crc >> 8));
  return out.size() - start;
}

}  // namespace mmeloc::flight_link
