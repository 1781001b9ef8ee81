#pragma once
// Latency and rate statistics shared by every service and benchmark: a fixed-memory log-linear
// histogram (HDR-style) for percentiles, a windowed rate meter, and the process's own CPU and
// resident memory as the kernel accounts them.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

namespace mmeloc::stats {

/// Histogram of non-negative integer values (typically nanoseconds) with bounded relative error:
/// values are bucketed by their power of two and then into `kSubBuckets` linear sub-buckets, so
/// any reported percentile is within 1/kSubBuckets (0.8 %) of a recorded value above it.
/// Memory is fixed (64 * 128 counters); record() is O(1) and allocation-free.
class LatencyHistogram {
 public:
  static constexpr int kSubBucketBits = 7;
  static constexpr int kSubBuckets = 1 << kSubBucketBits;

  void record(std::uint64_t value);
  void merge(const LatencyHistogram& other);
  void reset();

  std::uint64_t count() const { return count_; }
  std::uint64_t min() const { return count_ ? min_ : 0; }
  std::uint64_t max() const { return max_; }
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  /// Smallest bucket upper bound below which at least q (0..1) of the recorded values lie,
  /// clamped to [min(), max()]. 0 for an empty histogram.
  std::uint64_t percentile(double q) const;

 private:
  static int bucket_index(std::uint64_t v);
  static std::uint64_t bucket_upper(int index);
  std::array<std::uint64_t, 64 * kSubBuckets> counts_{};
  std::uint64_t count_ = 0;
  std::uint64_t sum_ = 0;
  std::uint64_t min_ = UINT64_MAX;
  std::uint64_t max_ = 0;
};

/// Events per second over a sliding window of whole intervals, fed with the caller's clock so
/// it is deterministic under test. Keeps the last `window_ns` of timestamps' counts in buckets.
class RateMeter {
 public:
  explicit RateMeter(std::int64_t window_ns = 1'000'000'000, int buckets = 10);
  /// `n` items happened at `now_ns` (monotonic, non-decreasing).
  void add(std::int64_t now_ns, std::uint64_t n = 1);
  /// Items per second over the window ending at `now_ns`.
  double rate(std::int64_t now_ns) const;
  std::uint64_t total() const { return total_; }

 private:
  void advance(std::int64_t now_ns) const;
  std::int64_t bucket_ns_;
  mutable std::vector<std::uint64_t> buckets_;
  mutable std::int64_t head_bucket_ = INT64_MIN;  // index (time / bucket_ns_) of the newest bucket
  std::uint64_t total_ = 0;
};

/// CPU time and resident memory of this process from /proc/self.
struct ProcessUsage {
  double cpu_seconds = 0.0;      ///< [s] user + system since the process started
  std::uint64_t rss_bytes = 0;   ///< [B] resident set size now
  std::uint64_t peak_rss_bytes = 0;  ///< [B] high-water mark (VmHWM)
};
ProcessUsage read_process_usage();

/// Turns successive ProcessUsage readings into a CPU share (1.0 = one core busy).
class CpuLoadMeter {
 public:
  /// CPU cores used since the previous call (first call: since construction).
  double sample(std::int64_t now_ns);
  explicit CpuLoadMeter(std::int64_t now_ns);

 private:
  std::int64_t last_ns_;
  double last_cpu_s_;
};

/// Monotonic clock and wall clock in integer nanoseconds.
std::int64_t monotonic_ns();
std::int64_t wall_ns();

}  // namespace mmeloc::stats
