#pragma once
// The recording file ("bag"): one SQLite database per file, in the spirit of a robotics bag.
//
//   meta(key TEXT PRIMARY KEY, value TEXT)            format = mmeloc-bag, version = 1, ...
//   topics(id, name, type_name, idl, qos, pad)        one row per (topic, pad); idl is the
//                                                     self-contained IDL text of type_name
//   messages(id, topic_id, source_ns, receive_ns,     one row per sample, in arrival order; data is
//            writer_seq, size, data BLOB)             the serialised payload with its 4-byte CDR
//                                                     encapsulation header
//   gaps(id, topic_id, writer_guid, first_missing,    samples that could not be received or were
//        missing, reason, receive_ns)                 dropped by the recorder, per writer
//
// WAL journal; messages are written in batched transactions that the caller commits (the recorder
// commits at least every 200 ms), so a process killed at any moment leaves a valid file holding
// every message of the last commit. Indices on (topic_id, receive_ns), receive_ns and source_ns
// serve time-range reads. A cleanly closed file is checkpointed back to a single file (journal mode
// DELETE), so it can be copied and opened read-only on its own.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace mmeloc::recorder {

inline constexpr const char* kBagFormat = "mmeloc-bag";
inline constexpr int kBagVersion = 1;

/// Any failure of the storage. `disk_full()` when SQLite reports the disk (or the configured page
/// limit) full: the recording cannot continue, the file as last committed stays valid.
class BagError : public std::runtime_error {
 public:
  explicit BagError(const std::string& what, bool disk_full = false)
      : std::runtime_error(what), disk_full_(disk_full) {}
  bool disk_full() const { return disk_full_; }

 private:
  bool disk_full_;
};

/// The file given to a reader is not a usable recording (missing, foreign, corrupt, newer version).
class BagFormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct TopicInfo {
  std::string name;       ///< DDS topic, e.g. "mmeloc/drone_location"
  std::string type_name;  ///< e.g. "mmeloc::msg::DroneLocation"
  std::string idl;        ///< self-contained IDL text defining type_name
  std::string qos;        ///< QoS profile of the topic's publishers (replay uses it)
  std::string pad;        ///< pad id the samples came from (Header.pad_id)
};

struct TopicRecord : TopicInfo {
  std::int64_t id = 0;
  std::uint64_t message_count = 0;
  std::uint64_t bytes = 0;               ///< [B] payload bytes
  std::int64_t first_receive_ns = 0;     ///< [ns] wall clock
  std::int64_t last_receive_ns = 0;      ///< [ns] wall clock
  std::uint64_t missing = 0;             ///< samples recorded as missing (gaps table)
};

/// One sample as written.
struct MessageIn {
  std::int64_t topic_id = 0;
  std::int64_t source_ns = 0;   ///< [ns] writer's wall clock at write() (DDS source timestamp)
  std::int64_t receive_ns = 0;  ///< [ns] recorder's wall clock at reception
  std::uint64_t writer_seq = 0; ///< RTPS sequence number in its writer
  std::span<const std::uint8_t> data;  ///< CDR payload with encapsulation header
};

/// One sample as read; `data` points into the reader's statement and is valid during the callback.
struct MessageOut {
  std::int64_t id = 0;
  std::int64_t topic_id = 0;
  std::int64_t source_ns = 0;
  std::int64_t receive_ns = 0;
  std::uint64_t writer_seq = 0;
  std::span<const std::uint8_t> data;
};

/// Samples that were not received (RTPS sequence gap, DDS lost/rejected) or were dropped by the
/// recorder itself (queue full because the disk could not keep up).
struct GapRecord {
  std::int64_t topic_id = 0;
  std::string writer_guid;          ///< hex; empty when not attributable to one writer
  std::uint64_t first_missing = 0;  ///< first missing RTPS sequence number (0 if unknown)
  std::uint64_t missing = 0;        ///< samples missing
  std::string reason;               ///< "sequence_gap", "recorder_overflow", "dds_lost", ...
  std::int64_t receive_ns = 0;      ///< [ns] wall clock when noticed
};

struct BagOptions {
  /// FULL: a commit survives a machine crash (fsync per commit); NORMAL: survives a process crash.
  bool synchronous_full = true;
  /// SQLite max_page_count (0 = unlimited): makes "disk full" testable and bounds one file.
  std::int64_t max_page_count = 0;
  /// [B] SQLite page size of a new file (512..65536, a power of two; 0 = SQLite's 4096). Large
  /// pages keep an event packet in one or two pages instead of a chain of overflow pages: 64 KiB
  /// halves the CPU per recorded second of a full pad (bench/recorder).
  int page_size = 65536;
  /// [B] SQLite page cache of the writer; 0 = SQLite's default (2 MB). Measured (bench/recorder):
  /// a larger cache costs more CPU per recorded second (4 MiB +20 %, 16 MiB +130 %), not less.
  std::int64_t cache_bytes = 0;
};

/// Writes one recording file. Not thread-safe: one writer thread owns it.
class BagWriter {
 public:
  /// Creates `path` (must not exist). Throws BagError.
  BagWriter(const std::filesystem::path& path, const BagOptions& options = {});
  /// Commits what is pending and closes (errors are logged, not thrown).
  ~BagWriter();
  BagWriter(const BagWriter&) = delete;
  BagWriter& operator=(const BagWriter&) = delete;

  /// Registers a topic; returns its id. Commits at once (topics are rare and must precede data).
  std::int64_t add_topic(const TopicInfo& topic);
  /// Appends a message to the open transaction (begun if none).
  void write(const MessageIn& message);
  void add_gap(const GapRecord& gap);
  void set_meta(const std::string& key, const std::string& value);
  /// Commits the open transaction, if any. Throws BagError (disk_full() when out of space); the
  /// messages of that transaction are then lost and the file holds the previous commit.
  void commit();
  /// Commits, checkpoints the WAL into the file and switches it to a single file. Idempotent.
  void close();

  bool in_transaction() const { return in_txn_; }
  std::uint64_t pending_messages() const { return pending_; }
  std::uint64_t committed_messages() const { return committed_; }
  /// [B] database size now (pages in use x page size), WAL not counted.
  std::uint64_t file_bytes() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  void begin();
  [[noreturn]] void fail(const std::string& what, int rc) const;

  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* insert_message_ = nullptr;
  sqlite3_stmt* insert_gap_ = nullptr;
  bool in_txn_ = false;
  std::uint64_t pending_ = 0;
  std::uint64_t committed_ = 0;
};

struct ReadFilter {
  std::vector<std::string> topics;  ///< empty = all
  std::vector<std::string> pads;    ///< empty = all
  std::optional<std::int64_t> from_receive_ns;  ///< inclusive
  std::optional<std::int64_t> to_receive_ns;    ///< exclusive
};

/// Reads a recording without modifying it (read-only connection).
class BagReader {
 public:
  /// Throws BagFormatError with a message naming the file and what is wrong with it: missing,
  /// not SQLite, SQLite but not a recording, a newer format version, or corrupt (quick_check).
  explicit BagReader(const std::filesystem::path& path, bool check = true);
  ~BagReader();
  BagReader(const BagReader&) = delete;
  BagReader& operator=(const BagReader&) = delete;

  std::map<std::string, std::string> meta() const;
  /// Every topic with its counts, in id order.
  std::vector<TopicRecord> topics() const;
  std::vector<GapRecord> gaps() const;
  /// Messages passing `filter`, in recording (arrival) order. `fn` returns false to stop.
  void for_each(const ReadFilter& filter,
                const std::function<bool(const TopicRecord&, const MessageOut&)>& fn) const;
  /// "ok" or SQLite's integrity_check report.
  std::string integrity_check() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
  sqlite3* db_ = nullptr;
};

}  // namespace mmeloc::recorder
