#include "mmeloc/stats/stats.hpp"

#include <algorithm>
#include <cmath>
#include <bit>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>
#include <unistd.h>

namespace mmeloc::stats {

// Values below kSubBuckets map one-to-one; above, each power-of-two range [2^k, 2^(k+1)) is
// split into kSubBuckets equal parts. Index = (k - kSubBucketBits + 1) * kSubBuckets + sub.
int LatencyHistogram::bucket_index(std::uint64_t v) {
  if (v < static_cast<std::uint64_t>(kSubBuckets)) return static_cast<int>(v);
  const int k = 63 - std::countl_zero(v);  // floor(log2 v) >= kSubBucketBits
  const int shift = k - kSubBucketBits;
  const int sub = static_cast<int>((v >> shift) - kSubBuckets);  // 0..kSubBuckets-1
  return (shift + 1) * kSubBuckets + sub;
}

std::uint64_t LatencyHistogram::bucket_upper(int index) {
  if (index < kSubBuckets) return static_cast<std::uint64_t>(index);
  const int shift = index / kSubBuckets - 1;
  const std::uint64_t sub = static_cast<std::uint64_t>(index % kSubBuckets);
  const std::uint64_t lower = (static_cast<std::uint64_t>(kSubBuckets) + sub) << shift;
  return lower + ((std::uint64_t{1} << shift) - 1);
}

void LatencyHistogram::record(std::uint64_t value) {
  ++counts_[static_cast<std::size_t>(bucket_index(value))];
  ++count_;
  sum_ += value;
  min_ = std::min(min_, value);
  max_ = std::max(max_, value);
}

void LatencyHistogram::merge(const LatencyHistogram& other) {
  for (std::size_t i = 0; i < counts_.size(); ++i) counts_[i] += other.counts_[i];
  count_ += other.count_;
  sum_ += other.sum_;
  min_ = std::min(min_, other.min_);
  max_ = std::max(max_, other.max_);
}

void LatencyHistogram::reset() { *this = LatencyHistogram(); }

std::uint64_t LatencyHistogram::percentile(double q) const {
  if (count_ == 0) return 0;
  q = std::clamp(q, 0.0, 1.0);
  // Rank of the value asked for, 1-based: the smallest value with at least q of the data at or
  // below it (nearest-rank definition).
  const auto rank = std::max<std::uint64_t>(
      1, static_cast<std::uint64_t>(std::ceil(q * static_cast<double>(count_))));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < counts_.size(); ++i) {
    seen += counts_[i];
    if (seen >= rank) return std::clamp(bucket_upper(static_cast<int>(i)), min_, max_);
  }
  return max_;
}

RateMeter::RateMeter(std::int64_t window_ns, int buckets)
    : bucket_ns_(std::max<std::int64_t>(1, window_ns / std::max(1, buckets))),
      buckets_(static_cast<std::size_t>(std::max(1, buckets)), 0) {}

void RateMeter::advance(std::int64_t now_ns) const {
  const std::int64_t b = now_ns / bucket_ns_;
  const auto n = static_cast<std::int64_t>(buckets_.size());
  if (head_bucket_ == INT64_MIN || b - head_bucket_ >= n) {
    std::fill(buckets_.begin(), buckets_.end(), 0);
  } else {
    for (std::int64_t i = head_bucket_ + 1; i <= b; ++i)
      buckets_[static_cast<std::size_t>(((i % n) + n) % n)] = 0;
  }
  if (head_bucket_ == INT64_MIN || b > head_bucket_) head_bucket_ = b;
}

void RateMeter::add(std::int64_t now_ns, std::uint64_t n) {
  advance(now_ns);
  const auto nb = static_cast<std::int64_t>(buckets_.size());
  buckets_[static_cast<std::size_t>((((now_ns / bucket_ns_) % nb) + nb) % nb)] += n;
  total_ += n;
}

double RateMeter::rate(std::int64_t now_ns) const {
  advance(now_ns);
  std::uint64_t sum = 0;
  for (auto c : buckets_) sum += c;
  const double window_s =
      static_cast<double>(bucket_ns_) * static_cast<double>(buckets_.size()) * 1e-9;
  return static_cast<double>(sum) / window_s;
}

ProcessUsage read_process_usage() {
  ProcessUsage u;
  // /proc/self/stat fields 14 and 15 (utime, stime) in clock ticks; the command name (field 2)
  // may contain spaces, so parse after its closing parenthesis.
  std::ifstream stat("/proc/self/stat");
  std::string line;
  if (std::getline(stat, line)) {
    const auto close = line.rfind(')');
    if (close != std::string::npos) {
      std::istringstream rest(line.substr(close + 2));
      std::string field;
      unsigned long long utime = 0, stime = 0;
      for (int i = 3; i <= 15 && rest >> field; ++i) {
        if (i == 14) utime = std::stoull(field);
        if (i == 15) stime = std::stoull(field);
      }
      const long ticks = sysconf(_SC_CLK_TCK);
      u.cpu_seconds = static_cast<double>(utime + stime) / static_cast<double>(ticks > 0 ? ticks : 100);
    }
  }
  std::ifstream status("/proc/self/status");
  while (std::getline(status, line)) {
    unsigned long long kb = 0;
    if (std::sscanf(line.c_str(), "VmRSS: %llu kB", &kb) == 1) u.rss_bytes = kb * 1024;
    if (std::sscanf(line.c_str(), "VmHWM: %llu kB", &kb) == 1) u.peak_rss_bytes = kb * 1024;
  }
  return u;
}

CpuLoadMeter::CpuLoadMeter(std::int64_t now_ns)
    : last_ns_(now_ns), last_cpu_s_(read_process_usage().cpu_seconds) {}

double CpuLoadMeter::sample(std::int64_t now_ns) {
  const double cpu = read_process_usage().cpu_seconds;
  const double dt = static_cast<double>(now_ns - last_ns_) * 1e-9;
  const double load = dt > 0 ? (cpu - last_cpu_s_) / dt : 0.0;
  last_ns_ = now_ns;
  last_cpu_s_ = cpu;
  return load;
}

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

std::int64_t wall_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

}  // namespace mmeloc::stats
