#include "mmeloc/recorder/gap_tracker.hpp"

namespace mmeloc::recorder {

Gap GapTracker::advance(std::size_t topic, std::uint64_t& last_seq, bool first,
                        std::uint64_t seq) {
  if (first) return {};
  const std::uint64_t last = last_seq;
  last_seq = seq;
  if (seq <= last + 1) return {};  // in order, or the writer restarted
  const Gap gap{last + 1, seq - last - 1};
  missing_[topic] += gap.missing;
  return gap;
}

Gap GapTracker::observe(std::size_t topic, const std::string& writer, std::uint64_t seq) {
  auto [it, inserted] = last_.try_emplace({topic, writer}, seq);
  return advance(topic, it->second, inserted, seq);
}

Gap GapTracker::observe(std::size_t topic, const std::array<std::uint8_t, 16>& writer,
                        std::uint64_t seq) {
  auto [it, inserted] = last_by_guid_.try_emplace({topic, writer}, seq);
  return advance(topic, it->second, inserted, seq);
}

std::uint64_t GapTracker::missing(std::size_t topic) const {
  auto it = missing_.find(topic);
  return it == missing_.end() ? 0 : it->second;
}

}  // namespace mmeloc::recorder
