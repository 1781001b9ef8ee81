#pragma once
// A recording as a series of numbered bag files: a new file when the current one reaches a size or
// a duration, and a disk budget over all files of the recording (the oldest file is removed first,
// and logged). Topics are registered once and re-registered in every new file.
//
//   SplitWriter w({.output = "run.db3", .max_file_bytes = 256 << 20, .disk_budget_bytes = 2 << 30});
//   auto t = w.add_topic(info);
//   w.write(t, {.source_ns = ..., .receive_ns = ..., .writer_seq = ..., .data = bytes});
//   w.commit();   // at least every 200 ms; may start the next file
//
// Without splitting the file is `output` itself; with splitting the files are
// `<stem>_0000<ext>`, `<stem>_0001<ext>`, ... next to it.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mmeloc/recorder/bag.hpp>
#include <vector>

namespace mmeloc::recorder {

struct SplitOptions {
  std::filesystem::path output;
  std::uint64_t max_file_bytes = 0;        ///< [B] start a new file beyond this; 0 = never
  std::int64_t max_file_duration_ns = 0;   ///< [ns] receive-time span of one file; 0 = unlimited
  std::uint64_t disk_budget_bytes = 0;     ///< [B] all files of the recording; 0 = unlimited
  BagOptions bag;
};

class SplitWriter {
 public:
  /// Opens the first file. Throws BagError; std::invalid_argument for inconsistent options
  /// (a budget needs splitting, and at least two files' worth of it).
  explicit SplitWriter(SplitOptions options);
  ~SplitWriter();
  SplitWriter(const SplitWriter&) = delete;
  SplitWriter& operator=(const SplitWriter&) = delete;

  /// Registers a topic of the recording; returns its index (not a file's topic id).
  std::size_t add_topic(const TopicInfo& topic);
  /// `m.topic_id` is ignored; the topic is `topic`.
  void write(std::size_t topic, MessageIn m);
  void add_gap(std::size_t topic, GapRecord gap);
  /// Sets a meta key in the current file and in every later one.
  void set_meta(const std::string& key, const std::string& value);
  /// Commits the current file, then starts the next one when it is due. Throws BagError.
  void commit();
  void close();

  /// Files of the recording present now, oldest first.
  const std::vector<std::filesystem::path>& files() const { return files_; }
  std::uint64_t files_removed() const { return files_removed_; }
  std::uint64_t committed_messages() const { return committed_total_; }
  std::uint64_t pending_messages() const { return bag_ ? bag_->pending_messages() : 0; }
  bool splitting() const { return options_.max_file_bytes > 0 || options_.max_file_duration_ns > 0; }

 private:
  void open_next();
  void finish_file();
  BagWriter& current();
  std::int64_t file_topic_id(std::size_t topic);
  void enforce_budget();

  SplitOptions options_;
  std::unique_ptr<BagWriter> bag_;
  std::vector<TopicInfo> topics_;
  std::map<std::string, std::string> meta_;
  std::vector<std::int64_t> file_ids_;  // per topic: id in the current file, 0 = not yet added
  std::vector<std::filesystem::path> files_;
  int next_index_ = 0;
  std::int64_t first_receive_ns_ = 0;  // of the current file, 0 = none yet
  std::int64_t last_receive_ns_ = 0;
  std::uint64_t committed_before_ = 0;  // messages committed in earlier files
  std::uint64_t committed_total_ = 0;
  std::uint64_t files_removed_ = 0;
};

/// Total size on disk of a bag file with its WAL and shared-memory files.
std::uint64_t bag_disk_bytes(const std::filesystem::path& file);

}  // namespace mmeloc::recorder
