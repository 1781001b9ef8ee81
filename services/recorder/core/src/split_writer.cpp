#include "mmeloc/recorder/split_writer.hpp"

#include <spdlog/spdlog.h>

#include <cstdio>
#include <stdexcept>
#include <system_error>

namespace mmeloc::recorder {

std::uint64_t bag_disk_bytes(const std::filesystem::path& file) {
  std::uint64_t total = 0;
  for (const char* suffix : {"", "-wal", "-shm"}) {
    std::error_code ec;
    const auto n = std::filesystem::file_size(file.string() + suffix, ec);
    if (!ec) total += n;
  }
  return total;
}

SplitWriter::SplitWriter(SplitOptions options) : options_(std::move(options)) {
  if (options_.disk_budget_bytes > 0) {
    if (options_.max_file_bytes == 0) {
      throw std::invalid_argument("a disk budget needs split.max_file_bytes, so that old files "
                                  "can be removed");
    }
    if (options_.disk_budget_bytes < 2 * options_.max_file_bytes) {
      throw std::invalid_argument("disk budget must hold at least two files (2 x max_file_bytes)");
    }
  }
  open_next();
}

SplitWriter::~SplitWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("recorder: closing the recording: {}", e.what());
  }
}

void SplitWriter::open_next() {
  std::filesystem::path path = options_.output;
  if (splitting()) {
    char index[16];
    std::snprintf(index, sizeof index, "_%04d", next_index_);
    path = options_.output.parent_path() /
           (options_.output.stem().string() + index + options_.output.extension().string());
  }
  ++next_index_;
  finish_file();  // one open file at a time
  bag_ = std::make_unique<BagWriter>(path, options_.bag);
  files_.push_back(path);
  bag_->set_meta("file_index", std::to_string(next_index_ - 1));
  for (const auto& [k, v] : meta_) bag_->set_meta(k, v);
  file_ids_.assign(topics_.size(), 0);
  first_receive_ns_ = last_receive_ns_ = 0;
  spdlog::info("recorder: recording into {}", path.string());
  enforce_budget();
}

void SplitWriter::finish_file() {
  if (!bag_) return;
  bag_->close();
  committed_before_ += bag_->committed_messages();
  committed_total_ = committed_before_;
  spdlog::info("recorder: closed {} ({} messages)", bag_->path().string(),
               bag_->committed_messages());
  bag_.reset();
}

BagWriter& SplitWriter::current() {
  if (!bag_) open_next();
  return *bag_;
}

void SplitWriter::enforce_budget() {
  if (options_.disk_budget_bytes == 0) return;
  auto total = [&] {
    std::uint64_t sum = 0;
    for (const auto& f : files_) sum += bag_disk_bytes(f);
    return sum;
  };
  // The current file may still grow to max_file_bytes: keep room for it.
  while (files_.size() > 1 && total() + options_.max_file_bytes > options_.disk_budget_bytes) {
    const std::filesystem::path oldest = files_.front();
    const std::uint64_t bytes = bag_disk_bytes(oldest);
    std::error_code ec;
    std::filesystem::remove(oldest, ec);
    if (ec) {
      spdlog::error("recorder: disk budget: cannot remove {}: {}", oldest.string(), ec.message());
      return;
    }
    files_.erase(files_.begin());
    ++files_removed_;
    spdlog::warn("recorder: disk budget {} B reached: removed the oldest file {} ({} B)",
                 options_.disk_budget_bytes, oldest.string(), bytes);
  }
}

std::size_t SplitWriter::add_topic(const TopicInfo& topic) {
  topics_.push_back(topic);
  file_ids_.push_back(0);
  return topics_.size() - 1;
}

std::int64_t SplitWriter::file_topic_id(std::size_t topic) {
  BagWriter& bag = current();
  std::int64_t& id = file_ids_.at(topic);
  if (id == 0) id = bag.add_topic(topics_[topic]);
  return id;
}

void SplitWriter::write(std::size_t topic, MessageIn m) {
  m.topic_id = file_topic_id(topic);
  current().write(m);
  if (first_receive_ns_ == 0) first_receive_ns_ = m.receive_ns;
  last_receive_ns_ = m.receive_ns;
}

void SplitWriter::add_gap(std::size_t topic, GapRecord gap) {
  gap.topic_id = file_topic_id(topic);
  current().add_gap(gap);
}

void SplitWriter::set_meta(const std::string& key, const std::string& value) {
  meta_[key] = value;
  current().set_meta(key, value);
}

void SplitWriter::commit() {
  if (!bag_) return;
  bag_->commit();
  committed_total_ = committed_before_ + bag_->committed_messages();
  const bool size_due = options_.max_file_bytes > 0 && bag_->file_bytes() >= options_.max_file_bytes;
  const bool time_due = options_.max_file_duration_ns > 0 && first_receive_ns_ != 0 &&
                        last_receive_ns_ - first_receive_ns_ >= options_.max_file_duration_ns;
  // The next file is opened by the next write, so a recording never ends with an empty file.
  if (size_due || time_due) finish_file();
}

void SplitWriter::close() { finish_file(); }

}  // namespace mmeloc::recorder
