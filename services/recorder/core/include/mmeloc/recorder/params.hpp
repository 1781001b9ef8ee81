#pragma once
// Recorder parameters (config/recorder/recorder.yaml, `version: 1`).

#include <cstdint>
#include <string>
#include <vector>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::recorder {

struct Params {
  struct Record {
    std::vector<std::string> pads{"*"};  ///< pad ids, or "*" for every pad (partition pad.*)
    std::vector<std::string> topics;     ///< DDS topics; empty = every mmE-Loc topic
    int commit_interval_ms = 100;        ///< [ms] longest time between commits, 10..200
    std::uint64_t queue_max_bytes = 256ull << 20;  ///< [B] received, not yet written
    bool synchronous_full = true;        ///< fsync per commit (survives a machine crash)
  } record;
  struct Split {
    std::uint64_t max_file_bytes = 0;    ///< [B] 0 = one file
    double max_file_duration_s = 0;      ///< [s] 0 = unlimited
    std::uint64_t disk_budget_bytes = 0; ///< [B] 0 = unlimited
  } split;
};

Params parse_params(const config::Reader& r);
/// Throws config::ConfigError naming the file, line and key.
Params load_params(const std::string& file);

}  // namespace mmeloc::recorder
