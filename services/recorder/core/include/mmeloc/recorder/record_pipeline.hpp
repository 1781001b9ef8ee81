#pragma once
// The recorder between reception and storage: a queue bounded in bytes, filled by any number of
// receiving threads, emptied by one writer thread into a SplitWriter in batched transactions.
//
//   RecordPipeline p(writer, {.commit_interval = 100ms, .queue_max_bytes = 256 << 20}, on_status);
//   const auto s = p.add_stream(topic_info, "A");   // before start()
//   p.start();
//   p.push(s, bytes, meta);   // listener thread: takes the buffer, hands back a recycled one
//   p.stop();                 // drains, commits, closes
//
// Bounded memory: a sample that would take the queue beyond `queue_max_bytes` is dropped and
// counted per (topic, pad); the counts are written into the recording as gap rows with reason
// "recorder_overflow" at the next batch, and the status turns to kDropping (the node's health
// WARN) until a commit interval passes without a drop. Accounting is exact: every pushed sample
// is committed, dropped (counted, gap rows), refused (pushed after stop()), or lost with a
// storage failure (kFailed).
//
// The writer thread commits at least every `commit_interval`, also in the middle of a long
// backlog; between commits it sleeps unless the queue holds `wake_bytes` (a context switch per
// sample would cost more than the writing). Sequence gaps per writer (RTPS sequence numbers) are
// written as gap rows with reason "sequence_gap". The pad of each sample is its Header.pad_id,
// else the stream's fallback pad.

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <mmeloc/recorder/gap_tracker.hpp>
#include <mmeloc/recorder/split_writer.hpp>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

namespace mmeloc::recorder {

struct PipelineOptions {
  std::chrono::milliseconds commit_interval{100};  ///< [ms] longest time between commits
  std::uint64_t queue_max_bytes = 256ull << 20;    ///< [B] received, not yet written
  /// [B] backlog that wakes the writer before its commit timer; 0 = min(4 MiB, bound / 4).
  std::uint64_t wake_bytes = 0;
  /// TEST ONLY, empty in production: called by the writer thread just before every commit, with
  /// the number of messages about to be committed (e.g. to sleep, making the storage slower than
  /// the input). The recorder never sets it.
  std::function<void(std::uint64_t pending)> test_only_before_commit{};
};

enum class PipelineStatus {
  kRecording,  ///< every sample received is queued
  kDropping,   ///< the queue was full in the last commit interval: samples are being dropped
  kFailed,     ///< the storage failed (e.g. disk full); nothing more is written
};

/// Delivery details of one sample (from DDS).
struct SampleDelivery {
  std::int64_t source_ns = 0;          ///< [ns] writer's wall clock at write()
  std::int64_t receive_ns = 0;         ///< [ns] our wall clock at reception
  std::uint64_t writer_seq = 0;        ///< RTPS sequence number in its writer
  std::array<std::uint8_t, 16> writer_guid{};
};

struct PipelineCounters {
  std::uint64_t pushed = 0;      ///< samples offered to push()
  std::uint64_t committed = 0;   ///< messages committed to the recording
  std::uint64_t dropped = 0;     ///< samples dropped because the queue was full
  std::uint64_t refused = 0;     ///< samples pushed after stop() or a storage failure
  std::uint64_t missing = 0;     ///< samples missing from writers' sequences (not received)
  std::uint64_t queue_bytes = 0; ///< [B] waiting now
  std::uint64_t queue_depth = 0; ///< samples waiting now
  std::uint64_t peak_queue_bytes = 0;  ///< [B] most ever waiting
  std::uint64_t files_removed = 0;     ///< by the disk budget
};

class RecordPipeline {
 public:
  /// Called on the thread that changed the status (a receiving thread for kDropping, the writer
  /// thread otherwise), with a short message.
  using StatusCallback = std::function<void(PipelineStatus, const std::string& message)>;

  RecordPipeline(SplitWriter& writer, PipelineOptions options, StatusCallback on_status = {});
  /// Stops (drains and closes) if still running.
  ~RecordPipeline();
  RecordPipeline(const RecordPipeline&) = delete;
  RecordPipeline& operator=(const RecordPipeline&) = delete;

  /// Before start(): one input stream (a topic as read from one partition). `topic.pad` is
  /// ignored: the topic is registered per pad as samples of that pad arrive.
  std::size_t add_stream(TopicInfo topic, std::string fallback_pad);
  /// Sets a meta key; the last ones (e.g. DDS loss counts) may be set until stop().
  void set_meta(const std::string& key, const std::string& value);
  /// Starts the writer thread.
  void start();
  /// Any thread. Queues the sample, taking `bytes` (CDR payload) and leaving a recycled, empty
  /// buffer in its place; or drops and counts it when the queue is full. True when queued.
  bool push(std::size_t stream, std::vector<std::uint8_t>& bytes, const SampleDelivery& delivery);
  /// Refuses further samples, writes everything queued, commits and closes the recording. True
  /// unless the storage failed (error() says why). Idempotent.
  bool stop();

  PipelineStatus status() const { return status_.load(); }
  PipelineCounters counters() const;
  /// The storage error, "disk full: ..." when out of space; empty while none.
  std::string error() const;

 private:
  struct Item {
    std::size_t stream = 0;
    std::vector<std::uint8_t> bytes;
    SampleDelivery delivery;
  };
  struct Stream {
    TopicInfo topic;
    std::string fallback_pad;
    std::vector<std::pair<std::string, std::size_t>> pads;  // pad -> SplitWriter topic
  };

  void write_loop();
  std::size_t topic_for(std::size_t stream, std::string_view pad);
  void write_item(const Item& item);
  void commit();
  void set_status(PipelineStatus s, const std::string& message);

  SplitWriter& writer_;
  const PipelineOptions options_;
  const std::uint64_t wake_bytes_;
  StatusCallback on_status_;
  std::vector<Stream> streams_;
  std::thread thread_;

  mutable std::mutex mutex_;  // guards everything down to `error_`
  std::condition_variable cv_;
  std::vector<Item> queue_;  // swapped with the writer's batch: no allocation once warm
  std::uint64_t queue_bytes_ = 0;
  std::uint64_t peak_queue_bytes_ = 0;
  std::vector<std::vector<std::uint8_t>> free_buffers_;  // recycled by the writer
  std::uint64_t free_capacity_ = 0;                      // [B] of free_buffers_
  std::map<std::pair<std::size_t, std::string>, std::uint64_t> overflow_;  // (stream, pad) -> n
  using WriterKey = std::pair<std::size_t, std::array<std::uint8_t, 16>>;  // (stream, GUID)
  std::map<WriterKey, std::uint64_t> dropped_by_writer_;  // dropped, not yet seen by the writer
  std::map<std::string, std::string> meta_;  // set_meta() not yet written
  bool stopping_ = false;
  bool failed_ = false;
  bool started_ = false;
  bool dropped_since_commit_ = false;
  std::string error_;

  // Writer thread only.
  GapTracker gaps_;
  std::map<WriterKey, std::uint64_t> dropped_unexplained_;  // drops no sequence gap showed yet

  std::mutex status_mutex_;
  std::atomic<PipelineStatus> status_{PipelineStatus::kRecording};
  std::atomic<std::uint64_t> pushed_{0};
  std::atomic<std::uint64_t> committed_{0};
  std::atomic<std::uint64_t> dropped_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> missing_{0};
  std::atomic<std::uint64_t> files_removed_{0};
};

}  // namespace mmeloc::recorder
