#include "mmeloc/recorder/params.hpp"

#include "mmeloc/config/reader.hpp"

namespace mmeloc::recorder {

Params parse_params(const config::Reader& root) {
  Params p;
  const auto r = root.section("record");
  p.record.pads = r.sequence<std::string>("pads");
  if (p.record.pads.empty()) r.fail("pads", "at least one pad id, or \"*\" for every pad");
  p.record.topics = r.sequence<std::string>("topics");
  p.record.commit_interval_ms = r.required<int>("commit_interval_ms", {10, 200}, "ms");
  p.record.queue_max_bytes =
      r.required<std::uint64_t>("queue_max_bytes", {1ull << 20, 1ull << 40}, "B");
  p.record.synchronous_full = r.choice("synchronous", {"full", "normal"}) == "full";

  const auto s = root.section("split");
  p.split.max_file_bytes = s.required<std::uint64_t>("max_file_bytes", {}, "B");
  if (p.split.max_file_bytes != 0 && p.split.max_file_bytes < (1ull << 20)) {
    s.fail("max_file_bytes", "0 (one file) or at least 1 MiB");
  }
  p.split.max_file_duration_s = s.required<double>("max_file_duration_s", {0.0, 1e7}, "s");
  p.split.disk_budget_bytes = s.required<std::uint64_t>("disk_budget_bytes", {}, "B");
  if (p.split.disk_budget_bytes != 0) {
    if (p.split.max_file_bytes == 0) {
      s.fail("disk_budget_bytes", "a disk budget needs max_file_bytes (old files are removed)");
    }
    if (p.split.disk_budget_bytes < 2 * p.split.max_file_bytes) {
      s.fail("disk_budget_bytes", "must hold at least two files (2 x max_file_bytes)");
    }
  }
  return p;
}

Params load_params(const std::string& file) {
  return config::load<Params>(file, 1, parse_params);
}

}  // namespace mmeloc::recorder
