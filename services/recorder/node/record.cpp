// `mmeloc-recorder record`: every selected topic of the selected pads into a bag.
//
// DDS listener threads copy each serialised sample into a queue bounded in bytes; one writer thread
// appends the queue to the open SQLite transaction and commits at least every commit_interval_ms.
// A full queue (the disk cannot keep up) drops the sample, counts it per topic, writes the count
// into the recording as a gap ("recorder_overflow") and turns the health to WARN; the recorder
// never grows beyond the bound. A storage error (disk full) stops the recording cleanly: the file
// keeps every message up to the last commit and the process exits 1 with one clear line.
#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <ctime>
#include <deque>
#include <map>
#include <mutex>
#include <thread>

#include "commands.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/recorder/cdr_header.hpp"
#include "mmeloc/recorder/gap_tracker.hpp"
#include "mmeloc/recorder/split_writer.hpp"
#include "topic_catalog.hpp"

namespace mmeloc::recorder_node {

namespace {

namespace mdds = mmeloc::dds;
namespace rec = mmeloc::recorder;

struct Item {
  std::size_t kind = 0;
  std::string partition;
  std::vector<std::uint8_t> bytes;
  std::int64_t source_ns = 0, receive_ns = 0;
  std::uint64_t writer_seq = 0;
  std::string writer_guid;
};

std::string hex(const std::array<std::uint8_t, 16>& guid) {
  static const char* digits = "0123456789abcdef";
  std::string s;
  for (auto b : guid) {
    s += digits[b >> 4];
    s += digits[b & 15];
  }
  return s;
}

/// The pad a partition names ("pad.A" -> "A"; "pad.*" -> "").
std::string pad_of_partition(const std::string& partition) {
  const std::string p = partition.substr(mdds::kPadPartitionPrefix.size());
  return p == "*" ? "" : p;
}

/// [B] backlog that wakes the writer before its commit timer (a quarter of the queue if smaller).
constexpr std::uint64_t kWakeBytes = 4ull << 20;

class Recorder {
 public:
  Recorder(const RecordOptions& options, mdds::ShutdownSignal& shutdown)
      : options_(options), shutdown_(shutdown) {}

  app::ExitCode run() {
    const auto& rp = options_.params.record;
    // Which topics and partitions.
    std::vector<std::size_t> kinds;
    const auto& cat = catalog();
    for (std::size_t i = 0; i < cat.size(); ++i) {
      bool wanted = rp.topics.empty();
      for (const auto& t : rp.topics) wanted = wanted || t == cat[i].topic;
      if (wanted) kinds.push_back(i);
    }
    for (const auto& t : rp.topics) {
      if (find_kind(t) == nullptr) {
        std::fprintf(stderr, "mmeloc-recorder: unknown topic '%s'\n", t.c_str());
        return app::ExitCode::kConfigError;
      }
    }
    std::vector<std::string> partitions;
    std::string health_pad = "airport";
    for (const auto& pad : rp.pads) {
      if (pad == "*") {
        partitions.emplace_back(mdds::kAllPadsPartition);
      } else {
        try {
          partitions.push_back(mdds::pad_partition(pad));
        } catch (const std::invalid_argument& e) {
          std::fprintf(stderr, "mmeloc-recorder: pad: %s\n", e.what());
          return app::ExitCode::kConfigError;
        }
      }
    }
    if (rp.pads.size() == 1 && rp.pads[0] != "*") health_pad = rp.pads[0];

    rec::SplitOptions split;
    split.output = options_.output;
    split.max_file_bytes = options_.params.split.max_file_bytes;
    split.max_file_duration_ns =
        static_cast<std::int64_t>(options_.params.split.max_file_duration_s * 1e9);
    split.disk_budget_bytes = options_.params.split.disk_budget_bytes;
    split.bag.synchronous_full = rp.synchronous_full;
    if (options_.max_page_count) split.bag.max_page_count = *options_.max_page_count;
    writer_ = std::make_unique<rec::SplitWriter>(split);

    // The writer runs before the first reader exists, so nothing waits in the queue unwritten.
    std::thread writer_thread([this] { write_loop(); });
    struct Joiner {
      Recorder* self;
      std::thread& t;
      ~Joiner() {
        if (t.joinable()) {
          {
            std::lock_guard lock(self->mutex_);
            self->stopping_ = true;
          }
          self->cv_.notify_all();
          t.join();
        }
      }
    } joiner{this, writer_thread};

    mdds::Participant participant(options_.dds.participant("recorder"));
    std::vector<std::pair<std::string, mdds::Reader<RawSample>>> readers;  // partition, reader
    for (const auto& partition : partitions) {
      for (std::size_t k : kinds) {
        readers.emplace_back(partition,
                             cat[k].make_reader(participant, partition,
                                                [this, k, partition](const RawSample& s,
                                                                     const mdds::SampleMeta& m) {
                                                  on_sample(k, partition, s, m);
                                                }));
      }
    }
    // Health from its own participant: this one registers every type, ServiceHealth included, as
    // raw (serialised) samples, which a typed writer cannot share.
    mdds::Participant health_participant(options_.dds.participant("recorder-health"));
    mdds::HealthPublisher health(
        health_participant, {.service = "recorder", .pad_id = health_pad, .instance = "recorder"},
        mdds::pad_partition(health_pad));
    health_ = &health;
    for (const auto& [partition, reader] : readers) health.add_input(reader);
    health.set_queue_depth_source([this] {
      std::lock_guard lock(mutex_);
      return static_cast<std::uint32_t>(queue_.size());
    });
    health.add_counter("committed_messages", [this] { return committed_.load(); });
    health.add_counter("overflow_dropped", [this] { return overflow_total_.load(); });
    health.add_counter("queue_bytes", [this] {
      std::lock_guard lock(mutex_);
      return queue_bytes_;
    });
    health.add_counter("files_removed", [this] { return files_removed_.load(); });

    health.start();
    health.set_status(msg::HEALTH_OK, "recording");
    spdlog::info("recorder: {} topics x {} partitions into {}", kinds.size(), partitions.size(),
                 options_.output);

    if (options_.duration_s > 0) {
      shutdown_.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(options_.duration_s * 1e9)));
    } else {
      shutdown_.wait();
    }

    // Stop receiving, then let the writer drain the queue, commit and close.
    std::vector<std::string> dds_losses;
    for (const auto& [partition, reader] : readers) {
      const auto c = reader.counters();
      if (c.lost + c.rejected > 0) {
        dds_losses.push_back(reader.topic() + "@" + partition + ": lost " +
                             std::to_string(c.lost) + ", rejected " + std::to_string(c.rejected));
      }
    }
    readers.clear();
    {
      std::lock_guard lock(mutex_);
      final_meta_["dds_losses"] = dds_losses.empty() ? "none" : "";
      for (const auto& l : dds_losses) final_meta_["dds_losses"] += l + "; ";
      stopping_ = true;
    }
    cv_.notify_all();
    writer_thread.join();
    health.set_status(failed_ ? msg::HEALTH_ERROR : msg::HEALTH_STOPPING,
                      failed_ ? "storage failed" : "stopped");
    health.stop();
    health_ = nullptr;

    std::printf("recorder: %llu messages committed in %zu file(s), %llu dropped (queue full), "
                "%llu missing (sequence gaps)\n",
                static_cast<unsigned long long>(committed_.load()), writer_->files().size(),
                static_cast<unsigned long long>(overflow_total_.load()),
                static_cast<unsigned long long>(missing_total_));
    if (failed_) {
      std::fprintf(stderr,
                   "mmeloc-recorder: %s; recording stopped, the file keeps the %llu messages "
                   "committed before\n",
                   error_.c_str(), static_cast<unsigned long long>(committed_.load()));
      return app::ExitCode::kRuntimeError;
    }
    return app::ExitCode::kOk;
  }

 private:
  std::uint64_t wake_bytes() const {
    return std::min(kWakeBytes, options_.params.record.queue_max_bytes / 4);
  }

  void on_sample(std::size_t kind, const std::string& partition, const RawSample& s,
                 const mdds::SampleMeta& m) {
    std::unique_lock lock(mutex_);
    if (stopping_ || failed_) return;
    if (queue_bytes_ + s.bytes.size() > options_.params.record.queue_max_bytes) {
      const auto h = rec::decode_header(s.bytes);
      ++overflow_[{kind, h ? h->pad_id : pad_of_partition(partition)}];
      const auto n = ++overflow_total_;
      lock.unlock();
      if ((n & (n - 1)) == 0) {  // 1, 2, 4, 8, ...: logged, but not once per sample
        spdlog::warn("recorder: the disk cannot keep up: {} samples dropped so far (queue full at "
                     "{} B)", n, options_.params.record.queue_max_bytes);
      }
      if (health_ != nullptr) health_->set_status(msg::HEALTH_WARN, "disk cannot keep up: dropping");
      return;
    }
    Item item;
    item.kind = kind;
    item.partition = partition;
    item.bytes = s.bytes;
    item.source_ns = m.source_timestamp_ns;
    item.receive_ns = m.reception_timestamp_ns;
    item.writer_seq = m.writer_sequence;
    item.writer_guid = hex(m.writer_guid);
    queue_bytes_ += item.bytes.size();
    queue_.push_back(std::move(item));
    // The writer wakes on its commit timer; waking it per sample costs a context switch per sample
    // (most of the recorder's CPU at a full pad). Only a large backlog wakes it early.
    const bool wake = queue_bytes_ >= wake_bytes();
    lock.unlock();
    if (wake) cv_.notify_one();
  }

  std::size_t topic_index(std::size_t kind, const std::string& pad) {
    auto [it, inserted] = topics_.try_emplace({kind, pad}, 0);
    if (inserted) {
      const TopicKind& k = catalog()[kind];
      it->second = writer_->add_topic(
          {.name = k.topic, .type_name = k.type_name, .idl = k.idl, .qos = k.writer_profile,
           .pad = pad});
    }
    return it->second;
  }

  void write_item(const Item& item) {
    const auto h = rec::decode_header(item.bytes);
    const std::string pad = h ? h->pad_id : pad_of_partition(item.partition);
    const std::size_t topic = topic_index(item.kind, pad);
    const rec::Gap gap = gaps_.observe(topic, item.writer_guid, item.writer_seq);
    if (gap.missing > 0) {
      writer_->add_gap(topic, {.writer_guid = item.writer_guid, .first_missing = gap.first_missing,
                               .missing = gap.missing, .reason = "sequence_gap",
                               .receive_ns = item.receive_ns});
      missing_total_ += gap.missing;
    }
    writer_->write(topic, {.source_ns = item.source_ns, .receive_ns = item.receive_ns,
                           .writer_seq = item.writer_seq, .data = item.bytes});
  }

  void write_overflow(const std::map<std::pair<std::size_t, std::string>, std::uint64_t>& overflow) {
    const std::int64_t now = std::chrono::duration_cast<std::chrono::nanoseconds>(
                                 std::chrono::system_clock::now().time_since_epoch())
                                 .count();
    for (const auto& [key, n] : overflow) {
      rec::GapRecord gap;
      gap.missing = n;
      gap.reason = "recorder_overflow";
      gap.receive_ns = now;
      writer_->add_gap(topic_index(key.first, key.second), gap);
    }
  }

  void write_loop() {
    const auto interval = std::chrono::milliseconds(options_.params.record.commit_interval_ms);
    auto next_commit = std::chrono::steady_clock::now() + interval;
    std::deque<Item> batch;
    try {
      {
        char created[32];
        const std::time_t t = std::time(nullptr);
        std::tm utc{};
        gmtime_r(&t, &utc);
        std::strftime(created, sizeof created, "%Y-%m-%dT%H:%M:%SZ", &utc);
        writer_->set_meta("created_utc", created);
        std::string pads;
        for (const auto& p : options_.params.record.pads) pads += (pads.empty() ? "" : ",") + p;
        writer_->set_meta("pads", pads);
        writer_->set_meta("dds_domain", std::to_string(options_.dds.domain_id));
      }
      for (;;) {
        bool stop = false;
        std::map<std::pair<std::size_t, std::string>, std::uint64_t> overflow;
        {
          std::unique_lock lock(mutex_);
          cv_.wait_until(lock, next_commit, [&] { return queue_bytes_ >= wake_bytes() || stopping_; });
          batch.swap(queue_);
          queue_bytes_ = 0;
          overflow.swap(overflow_);
          stop = stopping_;
        }
        for (const Item& item : batch) {
          write_item(item);
          // A long backlog is committed as it goes, never later than the interval.
          if (const auto now = std::chrono::steady_clock::now(); now >= next_commit) {
            writer_->commit();
            committed_.store(writer_->committed_messages());
            next_commit = now + interval;
          }
        }
        batch.clear();
        write_overflow(overflow);
        const auto now = std::chrono::steady_clock::now();
        if (now >= next_commit || stop) {
          if (stop) {
            std::lock_guard lock(mutex_);
            for (const auto& [k, v] : final_meta_) writer_->set_meta(k, v);
          }
          writer_->commit();
          committed_.store(writer_->committed_messages());
          files_removed_.store(writer_->files_removed());
          next_commit = now + interval;
        }
        if (stop) {
          std::lock_guard lock(mutex_);
          if (queue_.empty()) break;
        }
      }
      writer_->close();
      committed_.store(writer_->committed_messages());
    } catch (const std::exception& e) {
      {
        std::lock_guard lock(mutex_);
        failed_ = true;
        error_ = e.what();
        const auto* bag_error = dynamic_cast<const rec::BagError*>(&e);
        if (bag_error != nullptr && bag_error->disk_full()) error_ = "disk full: " + error_;
        queue_.clear();
        queue_bytes_ = 0;
      }
      spdlog::error("recorder: {}", error_);
      if (health_ != nullptr) health_->set_status(msg::HEALTH_ERROR, "storage failed");
      try {
        writer_->close();
      } catch (const std::exception& e2) {
        spdlog::error("recorder: closing after the error: {}", e2.what());
      }
      shutdown_.request();
    }
  }

  const RecordOptions& options_;
  mdds::ShutdownSignal& shutdown_;
  std::unique_ptr<rec::SplitWriter> writer_;
  mdds::HealthPublisher* health_ = nullptr;

  std::mutex mutex_;  // guards the queue, overflow_, stopping_, failed_, error_, final_meta_
  std::condition_variable cv_;
  std::deque<Item> queue_;
  std::uint64_t queue_bytes_ = 0;
  std::map<std::pair<std::size_t, std::string>, std::uint64_t> overflow_;
  bool stopping_ = false;
  bool failed_ = false;
  std::string error_;
  std::map<std::string, std::string> final_meta_;

  // Writer thread only.
  std::map<std::pair<std::size_t, std::string>, std::size_t> topics_;
  rec::GapTracker gaps_;
  std::uint64_t missing_total_ = 0;

  std::atomic<std::uint64_t> committed_{0};
  std::atomic<std::uint64_t> overflow_total_{0};
  std::atomic<std::uint64_t> files_removed_{0};
};

}  // namespace

app::ExitCode run_record(const RecordOptions& options, mdds::ShutdownSignal& shutdown) {
  Recorder recorder(options, shutdown);
  return recorder.run();
}

}  // namespace mmeloc::recorder_node
