#include "mmeloc/recorder/gap_tracker.hpp"

namespace mmeloc::recorder {

Gap GapTracker::observe(std::size_t topic, const std::string& writer, std::uint64_t seq) {
  auto [it, inserted] = last_.try_emplace({topic, writer}, seq);
  if (inserted) return {};
  const std::uint64_t last = it->second;
  it->second = seq;
  if (seq <= last + 1) return {};  // in order, or the writer restarted
  const Gap gap{last + 1, seq - last - 1};
  missing_[topic] += gap.missing;
  return gap;
}

std::uint64_t GapTracker::missing(std::size_t topic) const {
  auto it = missing_.find(topic);
  return it == missing_.end() ? 0 : it->second;
}

}  // namespace mmeloc::recorder
