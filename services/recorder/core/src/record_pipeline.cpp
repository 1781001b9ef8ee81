#include "mmeloc/recorder/record_pipeline.hpp"

#include <spdlog/spdlog.h>

#include <algorithm>

#include "mmeloc/recorder/cdr_header.hpp"

namespace mmeloc::recorder {

namespace {

std::string hex(const std::array<std::uint8_t, 16>& guid) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (auto b : guid) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

std::int64_t wall_now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

/// Recycled buffers kept for the receiving threads: enough for a few batches of small samples,
/// never more than this many bytes of capacity.
constexpr std::size_t kMaxFreeBuffers = 1024;
constexpr std::uint64_t kMaxFreeCapacity = 4ull << 20;  // [B]

}  // namespace

RecordPipeline::RecordPipeline(SplitWriter& writer, PipelineOptions options,
                               StatusCallback on_status)
    : writer_(writer),
      options_(std::move(options)),
      wake_bytes_(options_.wake_bytes > 0
                      ? options_.wake_bytes
                      : std::min<std::uint64_t>(4ull << 20, options_.queue_max_bytes / 4)),
      on_status_(std::move(on_status)) {}

RecordPipeline::~RecordPipeline() {
  try {
    stop();
  } catch (const std::exception& e) {
    spdlog::error("recorder: stopping: {}", e.what());
  }
}

std::size_t RecordPipeline::add_stream(TopicInfo topic, std::string fallback_pad) {
  if (started_) throw std::logic_error("RecordPipeline::add_stream after start()");
  streams_.push_back({std::move(topic), std::move(fallback_pad), {}});
  return streams_.size() - 1;
}

void RecordPipeline::set_meta(const std::string& key, const std::string& value) {
  std::lock_guard lock(mutex_);
  meta_[key] = value;
}

void RecordPipeline::start() {
  if (started_) return;
  started_ = true;
  thread_ = std::thread([this] { write_loop(); });
}

void RecordPipeline::set_status(PipelineStatus s, const std::string& message) {
  std::lock_guard lock(status_mutex_);  // the callbacks in the order of the changes
  const PipelineStatus old = status_.load();
  if (old == s || old == PipelineStatus::kFailed) return;
  status_.store(s);
  if (on_status_) on_status_(s, message);
}

bool RecordPipeline::push(std::size_t stream, std::vector<std::uint8_t>& bytes,
                          const SampleDelivery& delivery) {
  pushed_.fetch_add(1, std::memory_order_relaxed);
  std::unique_lock lock(mutex_);
  if (stopping_ || failed_) {
    // Not recording any more (stopped, or the storage failed): refused and counted apart.
    refused_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  if (queue_bytes_ + bytes.size() > options_.queue_max_bytes) {
    const auto pad = decode_pad_id(bytes);
    ++overflow_[{stream, pad ? std::string(*pad) : streams_[stream].fallback_pad}];
    ++dropped_by_writer_[{stream, delivery.writer_guid}];
    dropped_since_commit_ = true;
    lock.unlock();
    const auto n = dropped_.fetch_add(1, std::memory_order_relaxed) + 1;
    if ((n & (n - 1)) == 0) {  // 1, 2, 4, 8, ...: logged, but not once per sample
      spdlog::warn("recorder: the disk cannot keep up: {} samples dropped so far (queue full at "
                   "{} B)", n, options_.queue_max_bytes);
    }
    if (status_.load() == PipelineStatus::kRecording) {
      set_status(PipelineStatus::kDropping, "disk cannot keep up: dropping");
    }
    return false;
  }
  queue_bytes_ += bytes.size();
  peak_queue_bytes_ = std::max(peak_queue_bytes_, queue_bytes_);
  queue_.push_back({stream, std::move(bytes), delivery});
  if (!free_buffers_.empty()) {
    bytes = std::move(free_buffers_.back());
    free_buffers_.pop_back();
    free_capacity_ -= bytes.capacity();
  } else {
    bytes = {};
  }
  // The writer wakes on its commit timer; waking it per sample costs a context switch per sample.
  // Only a large backlog wakes it early.
  const bool wake = queue_bytes_ >= wake_bytes_;
  lock.unlock();
  if (wake) cv_.notify_one();
  return true;
}

std::size_t RecordPipeline::topic_for(std::size_t stream, std::string_view pad) {
  Stream& s = streams_[stream];
  for (const auto& [p, topic] : s.pads) {
    if (p == pad) return topic;
  }
  TopicInfo t = s.topic;
  t.pad = std::string(pad);
  const std::size_t topic = writer_.add_topic(t);
  s.pads.emplace_back(t.pad, topic);
  return topic;
}

void RecordPipeline::write_item(const Item& item) {
  const auto pad = decode_pad_id(item.bytes);
  const std::size_t topic =
      topic_for(item.stream, pad ? *pad : std::string_view(streams_[item.stream].fallback_pad));
  const SampleDelivery& d = item.delivery;
  Gap gap = gaps_.observe(topic, d.writer_guid, d.writer_seq);
  if (gap.missing > 0) {
    // Samples this pipeline dropped itself are in the recording as recorder_overflow already;
    // only the rest of the gap was not received.
    auto it = dropped_unexplained_.find({item.stream, d.writer_guid});
    if (it != dropped_unexplained_.end()) {
      const std::uint64_t ours = std::min(it->second, gap.missing);
      gap.missing -= ours;
      it->second -= ours;
      if (it->second == 0) dropped_unexplained_.erase(it);
    }
  }
  if (gap.missing > 0) {
    writer_.add_gap(topic, {.topic_id = 0, .writer_guid = hex(d.writer_guid), .first_missing = gap.first_missing,
                            .missing = gap.missing, .reason = "sequence_gap",
                            .receive_ns = d.receive_ns});
    missing_.fetch_add(gap.missing, std::memory_order_relaxed);
  }
  writer_.write(topic, {.source_ns = d.source_ns, .receive_ns = d.receive_ns,
                        .writer_seq = d.writer_seq, .data = item.bytes});
}

void RecordPipeline::commit() {
  if (options_.test_only_before_commit) options_.test_only_before_commit(writer_.pending_messages());
  writer_.commit();
  committed_.store(writer_.committed_messages());
  files_removed_.store(writer_.files_removed());
  bool dropped = false;
  {
    std::lock_guard lock(mutex_);
    dropped = dropped_since_commit_;
    dropped_since_commit_ = false;
  }
  if (!dropped && status_.load() == PipelineStatus::kDropping) {
    set_status(PipelineStatus::kRecording, "recording (the disk keeps up again)");
  }
}

void RecordPipeline::write_loop() {
  const auto interval = options_.commit_interval;
  auto next_commit = std::chrono::steady_clock::now() + interval;
  std::vector<Item> batch;
  std::vector<std::vector<std::uint8_t>> spent;
  std::uint64_t written_bytes = 0;  // of the batch, not yet taken off queue_bytes_
  // Hands the written buffers back to the receiving threads and takes their bytes off the bound.
  auto release = [&] {
    std::lock_guard lock(mutex_);
    queue_bytes_ -= written_bytes;
    written_bytes = 0;
    for (auto& b : spent) {
      if (free_buffers_.size() >= kMaxFreeBuffers ||
          free_capacity_ + b.capacity() > kMaxFreeCapacity) {
        break;
      }
      free_capacity_ += b.capacity();
      b.clear();
      free_buffers_.push_back(std::move(b));
    }
    spent.clear();
  };
  try {
    for (;;) {
      bool stop = false;
      std::map<std::pair<std::size_t, std::string>, std::uint64_t> overflow;
      std::map<std::string, std::string> meta;
      {
        std::unique_lock lock(mutex_);
        // queue_bytes_ counts the queue and the batch being written, so it is the whole backlog;
        // while the writer waits, the batch is empty.
        cv_.wait_until(lock, next_commit,
                       [&] { return queue_bytes_ >= wake_bytes_ || stopping_; });
        batch.swap(queue_);
        overflow.swap(overflow_);
        for (const auto& [key, n] : dropped_by_writer_) dropped_unexplained_[key] += n;
        dropped_by_writer_.clear();
        meta.swap(meta_);
        stop = stopping_;
      }
      for (const auto& [k, v] : meta) writer_.set_meta(k, v);
      for (Item& item : batch) {
        write_item(item);
        written_bytes += item.bytes.size();
        spent.push_back(std::move(item.bytes));
        // A long backlog is committed as it goes, never later than the interval.
        if (const auto now = std::chrono::steady_clock::now(); now >= next_commit) {
          commit();
          next_commit = now + interval;
          release();
        }
      }
      batch.clear();
      const std::int64_t now_ns = wall_now_ns();
      for (const auto& [key, n] : overflow) {
        writer_.add_gap(topic_for(key.first, key.second),
                        {.topic_id = 0, .writer_guid = "", .first_missing = 0, .missing = n,
                         .reason = "recorder_overflow", .receive_ns = now_ns});
      }
      const auto now = std::chrono::steady_clock::now();
      if (now >= next_commit || stop) {
        commit();
        next_commit = now + interval;
      }
      release();
      if (stop) {
        std::lock_guard lock(mutex_);
        if (queue_.empty() && overflow_.empty() && meta_.empty()) break;
      }
    }
    writer_.close();
    committed_.store(writer_.committed_messages());
  } catch (const std::exception& e) {
    std::string what = e.what();
    const auto* bag_error = dynamic_cast<const BagError*>(&e);
    if (bag_error != nullptr && bag_error->disk_full()) what = "disk full: " + what;
    {
      std::lock_guard lock(mutex_);
      failed_ = true;
      error_ = what;
      queue_.clear();
      queue_bytes_ = 0;
    }
    spdlog::error("recorder: {}", what);
    set_status(PipelineStatus::kFailed, "storage failed");
    try {
      writer_.close();
    } catch (const std::exception& e2) {
      spdlog::error("recorder: closing after the error: {}", e2.what());
    }
    committed_.store(writer_.committed_messages());
  }
}

bool RecordPipeline::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  std::lock_guard lock(mutex_);
  return !failed_;
}

PipelineCounters RecordPipeline::counters() const {
  PipelineCounters c;
  c.pushed = pushed_.load();
  c.committed = committed_.load();
  c.dropped = dropped_.load();
  c.refused = refused_.load();
  c.missing = missing_.load();
  c.files_removed = files_removed_.load();
  std::lock_guard lock(mutex_);
  c.queue_bytes = queue_bytes_;
  c.queue_depth = queue_.size();
  c.peak_queue_bytes = peak_queue_bytes_;
  return c;
}

std::string RecordPipeline::error() const {
  std::lock_guard lock(mutex_);
  return error_;
}

}  // namespace mmeloc::recorder
