#pragma once
// Sequence gaps per (topic, writer): every DDS writer numbers its samples 1, 2, 3, ... (RTPS
// sequence numbers), so a jump from n to n + k + 1 means k samples of that writer were not
// received. A sequence number that goes backwards (a writer restarted with the same GUID) restarts
// the count.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>

namespace mmeloc::recorder {

struct Gap {
  std::uint64_t first_missing = 0;  ///< first sequence number not received
  std::uint64_t missing = 0;        ///< how many
};

class GapTracker {
 public:
  /// Notes sample `seq` of `writer` on `topic`; returns the gap before it (missing == 0: none).
  /// The first sample seen of a writer opens no gap (the recorder may have joined late).
  Gap observe(std::size_t topic, const std::string& writer, std::uint64_t seq);
  /// The same for a writer named by its 16-byte GUID (no string built per sample).
  Gap observe(std::size_t topic, const std::array<std::uint8_t, 16>& writer, std::uint64_t seq);
  /// Samples missing so far on `topic` (every writer).
  std::uint64_t missing(std::size_t topic) const;

 private:
  Gap advance(std::size_t topic, std::uint64_t& last, bool first, std::uint64_t seq);

  std::map<std::pair<std::size_t, std::string>, std::uint64_t> last_;
  std::map<std::pair<std::size_t, std::array<std::uint8_t, 16>>, std::uint64_t> last_by_guid_;
  std::map<std::size_t, std::uint64_t> missing_;
};

}  // namespace mmeloc::recorder
