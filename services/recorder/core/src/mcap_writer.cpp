#include "mmeloc/recorder/mcap_writer.hpp"

#include <limits>
#include <stdexcept>

namespace mmeloc::recorder {

namespace {

constexpr std::uint8_t kMagic[8] = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

// Opcodes of the records used here.
constexpr std::uint8_t kHeader = 0x01, kFooter = 0x02, kSchema = 0x03, kChannel = 0x04,
                       kMessage = 0x05, kStatistics = 0x0b, kSummaryOffset = 0x0e,
                       kDataEnd = 0x0f;

// Little-endian primitives of the MCAP record bodies.
class Body {
 public:
  template <class T>
  Body& put(T v) {
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bytes_.push_back(static_cast<std::uint8_t>(static_cast<std::uint64_t>(v) >> (8 * i)));
    }
    return *this;
  }
  Body& str(const std::string& s) {  // uint32 length + UTF-8 bytes
    put(static_cast<std::uint32_t>(s.size()));
    bytes_.insert(bytes_.end(), s.begin(), s.end());
    return *this;
  }
  Body& raw(std::span<const std::uint8_t> b) {
    bytes_.insert(bytes_.end(), b.begin(), b.end());
    return *this;
  }
  Body& map(const std::map<std::string, std::string>& m) {  // uint32 byte length + pairs
    Body inner;
    for (const auto& [k, v] : m) inner.str(k).str(v);
    put(static_cast<std::uint32_t>(inner.bytes_.size()));
    return raw(inner.bytes_);
  }
  std::vector<std::uint8_t>& bytes() { return bytes_; }

 private:
  std::vector<std::uint8_t> bytes_;
};

}  // namespace

McapWriter::McapWriter(const std::filesystem::path& path, std::string profile, std::string library)
    : path_(path), out_(path, std::ios::binary | std::ios::trunc) {
  if (!out_) throw std::runtime_error(path.string() + ": cannot create the MCAP file");
  out_.write(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
  offset_ = sizeof kMagic;
  Body b;
  b.str(profile).str(library);
  record(kHeader, b.bytes());
}

McapWriter::~McapWriter() = default;

void McapWriter::record(std::uint8_t opcode, const std::vector<std::uint8_t>& body) {
  Body head;
  head.put(opcode).put(static_cast<std::uint64_t>(body.size()));
  out_.write(reinterpret_cast<const char*>(head.bytes().data()),
             static_cast<std::streamsize>(head.bytes().size()));
  out_.write(reinterpret_cast<const char*>(body.data()), static_cast<std::streamsize>(body.size()));
  if (!out_) throw std::runtime_error(path_.string() + ": write failed (disk full?)");
  offset_ += head.bytes().size() + body.size();
}

std::vector<std::uint8_t> McapWriter::schema_body(const Schema& s) {
  Body b;
  b.put(s.id).str(s.name).str(s.encoding);
  b.put(static_cast<std::uint32_t>(s.data.size()));
  b.raw({reinterpret_cast<const std::uint8_t*>(s.data.data()), s.data.size()});
  return std::move(b.bytes());
}

std::vector<std::uint8_t> McapWriter::channel_body(const Channel& c) {
  Body b;
  b.put(c.id).put(c.schema_id).str(c.topic).str(c.message_encoding).map(c.metadata);
  return std::move(b.bytes());
}

std::uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                     const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);  // 0 means "no schema"
  schemas_.push_back({id, name, encoding, data});
  record(kSchema, schema_body(schemas_.back()));
  return id;
}

std::uint16_t McapWriter::add_channel(std::uint16_t schema_id, const std::string& topic,
                                      const std::string& message_encoding,
                                      const std::map<std::string, std::string>& metadata) {
  const auto id = static_cast<std::uint16_t>(channels_.size());
  channels_.push_back({id, schema_id, topic, message_encoding, metadata});
  channel_counts_[id] = 0;
  record(kChannel, channel_body(channels_.back()));
  return id;
}

void McapWriter::add_message(std::uint16_t channel_id, std::uint32_t sequence,
                             std::uint64_t log_time, std::uint64_t publish_time,
                             std::span<const std::uint8_t> data) {
  Body b;
  b.put(channel_id).put(sequence).put(log_time).put(publish_time).raw(data);
  record(kMessage, b.bytes());
  if (message_count_ == 0 || log_time < start_time_) start_time_ = log_time;
  if (message_count_ == 0 || log_time > end_time_) end_time_ = log_time;
  ++message_count_;
  ++channel_counts_[channel_id];
}

void McapWriter::finish() {
  if (finished_) return;
  finished_ = true;
  {
    Body b;
    b.put(std::uint32_t{0});  // data_section_crc: 0 = not computed
    record(kDataEnd, b.bytes());
  }
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  if (!schemas_.empty()) {
    const std::uint64_t start = offset_;
    for (const auto& s : schemas_) record(kSchema, schema_body(s));
    groups.push_back({kSchema, start, offset_ - start});
  }
  if (!channels_.empty()) {
    const std::uint64_t start = offset_;
    for (const auto& c : channels_) record(kChannel, channel_body(c));
    groups.push_back({kChannel, start, offset_ - start});
  }
  {
    const std::uint64_t start = offset_;
    Body b;
    b.put(message_count_)
        .put(static_cast<std::uint16_t>(schemas_.size()))
        .put(static_cast<std::uint32_t>(channels_.size()))
        .put(std::uint32_t{0})   // attachment_count
        .put(std::uint32_t{0})   // metadata_count
        .put(std::uint32_t{0})   // chunk_count
        .put(start_time_)
        .put(end_time_);
    Body counts;
    for (const auto& [id, n] : channel_counts_) counts.put(id).put(n);
    b.put(static_cast<std::uint32_t>(counts.bytes().size())).raw(counts.bytes());
    record(kStatistics, b.bytes());
    groups.push_back({kStatistics, start, offset_ - start});
  }
  const std::uint64_t summary_offset_start = offset_;
  for (const auto& g : groups) {
    Body b;
    b.put(g.opcode).put(g.start).put(g.length);
    record(kSummaryOffset, b.bytes());
  }
  {
    Body b;
    b.put(summary_start).put(summary_offset_start).put(std::uint32_t{0});  // summary_crc unset
    record(kFooter, b.bytes());
  }
  out_.write(reinterpret_cast<const char*>(kMagic), sizeof kMagic);
  out_.close();
  if (!out_) throw std::runtime_error(path_.string() + ": cannot finish the MCAP file");
}

}  // namespace mmeloc::recorder
