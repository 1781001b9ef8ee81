#pragma once
// MCAP files (https://mcap.dev/spec, major version 0) written record by record: magic, Header,
// Schema / Channel / Message records in the data section, Data End, a summary section (every Schema
// and Channel again and one Statistics record), Summary Offset records and the Footer. Messages
// are not chunked, so no compression and no message index: a reader streams the data section or
// takes channels, schemas and counts from the summary.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace mmeloc::recorder {

class McapWriter {
 public:
  /// Creates `path` (truncating) and writes the magic and Header. Throws std::runtime_error.
  explicit McapWriter(const std::filesystem::path& path, std::string profile = "",
                      std::string library = "mmeloc-recorder");
  ~McapWriter();
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  /// Returns the schema id (1, 2, ...). `encoding` e.g. "omgidl"; `data` e.g. the IDL text.
  std::uint16_t add_schema(const std::string& name, const std::string& encoding,
                           const std::string& data);
  /// Returns the channel id (0, 1, ...). `message_encoding` e.g. "cdr".
  std::uint16_t add_channel(std::uint16_t schema_id, const std::string& topic,
                            const std::string& message_encoding,
                            const std::map<std::string, std::string>& metadata);
  /// [ns] log_time and publish_time.
  void add_message(std::uint16_t channel_id, std::uint32_t sequence, std::uint64_t log_time,
                   std::uint64_t publish_time, std::span<const std::uint8_t> data);
  /// Writes the summary and footer and closes the file. Throws std::runtime_error.
  void finish();

  std::uint64_t message_count() const { return message_count_; }

 private:
  struct Schema {
    std::uint16_t id;
    std::string name, encoding, data;
  };
  struct Channel {
    std::uint16_t id, schema_id;
    std::string topic, message_encoding;
    std::map<std::string, std::string> metadata;
  };
  void record(std::uint8_t opcode, const std::vector<std::uint8_t>& body);
  static std::vector<std::uint8_t> schema_body(const Schema& s);
  static std::vector<std::uint8_t> channel_body(const Channel& c);

  std::filesystem::path path_;
  std::ofstream out_;
  std::uint64_t offset_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
  bool finished_ = false;
};

}  // namespace mmeloc::recorder
