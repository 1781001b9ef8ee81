#include "mmeloc/recorder/bag.hpp"

#include <spdlog/spdlog.h>
#include <sqlite3.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <fstream>
#include <system_error>

namespace mmeloc::recorder {

namespace {

constexpr const char* kSchema = R"sql(
CREATE TABLE meta(key TEXT PRIMARY KEY, value TEXT NOT NULL);
CREATE TABLE topics(
  id INTEGER PRIMARY KEY,
  name TEXT NOT NULL,
  type_name TEXT NOT NULL,
  idl TEXT NOT NULL,
  qos TEXT NOT NULL,
  pad TEXT NOT NULL,
  UNIQUE(name, pad));
CREATE TABLE messages(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  source_ns INTEGER NOT NULL,
  receive_ns INTEGER NOT NULL,
  writer_seq INTEGER NOT NULL,
  size INTEGER NOT NULL,
  data BLOB NOT NULL);
CREATE INDEX messages_topic_time ON messages(topic_id, receive_ns);
CREATE INDEX messages_receive_time ON messages(receive_ns);
CREATE INDEX messages_source_time ON messages(source_ns);
CREATE TABLE gaps(
  id INTEGER PRIMARY KEY,
  topic_id INTEGER NOT NULL REFERENCES topics(id),
  writer_guid TEXT NOT NULL,
  first_missing INTEGER NOT NULL,
  missing INTEGER NOT NULL,
  reason TEXT NOT NULL,
  receive_ns INTEGER NOT NULL);
)sql";

bool is_full(int rc) { return (rc & 0xff) == SQLITE_FULL; }

void exec(sqlite3* db, const char* sql, const std::filesystem::path& path) {
  char* err = nullptr;
  const int rc = sqlite3_exec(db, sql, nullptr, nullptr, &err);
  if (rc != SQLITE_OK) {
    std::string what = path.string() + ": " + (err != nullptr ? err : sqlite3_errstr(rc));
    sqlite3_free(err);
    throw BagError(what, is_full(rc));
  }
}

/// RAII prepared statement for the reader.
class Statement {
 public:
  Statement(sqlite3* db, const std::string& sql) {
    if (sqlite3_prepare_v2(db, sql.c_str(), -1, &stmt_, nullptr) != SQLITE_OK) {
      const std::string what = sqlite3_errmsg(db);
      sqlite3_finalize(stmt_);
      throw BagFormatError(what);
    }
  }
  ~Statement() { sqlite3_finalize(stmt_); }
  Statement(const Statement&) = delete;
  Statement& operator=(const Statement&) = delete;
  sqlite3_stmt* get() const { return stmt_; }
  /// True while rows come; throws BagFormatError on a read error (e.g. corruption).
  bool step() {
    const int rc = sqlite3_step(stmt_);
    if (rc == SQLITE_ROW) return true;
    if (rc == SQLITE_DONE) return false;
    throw BagFormatError(sqlite3_errmsg(sqlite3_db_handle(stmt_)));
  }
  std::string text(int col) const {
    const auto* p = sqlite3_column_text(stmt_, col);
    return p != nullptr ? reinterpret_cast<const char*>(p) : "";
  }
  std::int64_t i64(int col) const { return sqlite3_column_int64(stmt_, col); }

 private:
  sqlite3_stmt* stmt_ = nullptr;
};

}  // namespace

// ---- BagWriter ----------------------------------------------------------------------------------

BagWriter::BagWriter(const std::filesystem::path& path, const BagOptions& options) : path_(path) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec)) {
    throw BagError(path.string() + ": exists already; a recording never overwrites a file");
  }
  const int rc = sqlite3_open_v2(path.c_str(), &db_,
                                 SQLITE_OPEN_READWRITE | SQLITE_OPEN_CREATE | SQLITE_OPEN_NOMUTEX,
                                 nullptr);
  if (rc != SQLITE_OK) {
    const std::string what = path.string() + ": cannot create: " +
                             (db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc));
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(what, is_full(rc));
  }
  try {
    if (options.page_size > 0) {
      exec(db_, ("PRAGMA page_size=" + std::to_string(options.page_size) + ";").c_str(), path_);
    }
    exec(db_, "PRAGMA journal_mode=WAL;", path_);
    if (options.cache_bytes > 0) {
      exec(db_, ("PRAGMA cache_size=-" + std::to_string(options.cache_bytes / 1024) + ";").c_str(),
           path_);
    }
    // Checkpoint the WAL back into the file every ~16 MiB (SQLite's default is 1000 pages).
    const int page = options.page_size > 0 ? options.page_size : 4096;
    exec(db_, ("PRAGMA wal_autocheckpoint=" + std::to_string(std::max(16, (16 << 20) / page)) + ";").c_str(),
         path_);
    exec(db_, options.synchronous_full ? "PRAGMA synchronous=FULL;" : "PRAGMA synchronous=NORMAL;",
         path_);
    // Large blobs are appended, never updated: no automatic checkpoints on the writer's thread
    // beyond SQLite's default 1000 pages is fine; keep the default.
    if (options.max_page_count > 0) {
      exec(db_, ("PRAGMA max_page_count=" + std::to_string(options.max_page_count) + ";").c_str(),
           path_);
    }
    exec(db_, "BEGIN;", path_);
    exec(db_, kSchema, path_);
    exec(db_, "COMMIT;", path_);
    set_meta("format", kBagFormat);
    set_meta("version", std::to_string(kBagVersion));
    commit();  // an empty recording is a valid recording from the start
    if (sqlite3_prepare_v2(db_,
                           "INSERT INTO messages(topic_id, source_ns, receive_ns, writer_seq, "
                           "size, data) VALUES(?,?,?,?,?,?)",
                           -1, &insert_message_, nullptr) != SQLITE_OK ||
        sqlite3_prepare_v2(db_,
                           "INSERT INTO gaps(topic_id, writer_guid, first_missing, missing, "
                           "reason, receive_ns) VALUES(?,?,?,?,?,?)",
                           -1, &insert_gap_, nullptr) != SQLITE_OK) {
      fail("cannot prepare statements", sqlite3_errcode(db_));
    }
  } catch (...) {
    sqlite3_finalize(insert_message_);
    sqlite3_finalize(insert_gap_);
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  }
}

BagWriter::~BagWriter() {
  try {
    close();
  } catch (const std::exception& e) {
    spdlog::error("recorder: closing {}: {}", path_.string(), e.what());
  }
  if (db_ != nullptr) {
    sqlite3_finalize(insert_message_);
    sqlite3_finalize(insert_gap_);
    sqlite3_close(db_);
  }
}

void BagWriter::fail(const std::string& what, int rc) const {
  throw BagError(path_.string() + ": " + what + ": " + sqlite3_errmsg(db_), is_full(rc));
}

void BagWriter::begin() {
  if (in_txn_) return;
  exec(db_, "BEGIN;", path_);
  in_txn_ = true;
}

std::int64_t BagWriter::add_topic(const TopicInfo& topic) {
  commit();  // a topic is committed on its own, before any of its messages
  sqlite3_stmt* stmt = nullptr;
  if (sqlite3_prepare_v2(db_,
                         "INSERT INTO topics(name, type_name, idl, qos, pad) VALUES(?,?,?,?,?)", -1,
                         &stmt, nullptr) != SQLITE_OK) {
    fail("cannot prepare topic insert", sqlite3_errcode(db_));
  }
  sqlite3_bind_text(stmt, 1, topic.name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, topic.type_name.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 3, topic.idl.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 4, topic.qos.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 5, topic.pad.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    fail("cannot add topic " + topic.name + " (pad " + topic.pad + ")", rc);
  }
  return sqlite3_last_insert_rowid(db_);
}

void BagWriter::write(const MessageIn& m) {
  begin();
  sqlite3_bind_int64(insert_message_, 1, m.topic_id);
  sqlite3_bind_int64(insert_message_, 2, m.source_ns);
  sqlite3_bind_int64(insert_message_, 3, m.receive_ns);
  sqlite3_bind_int64(insert_message_, 4, static_cast<sqlite3_int64>(m.writer_seq));
  sqlite3_bind_int64(insert_message_, 5, static_cast<sqlite3_int64>(m.data.size()));
  sqlite3_bind_blob64(insert_message_, 6, m.data.data(), m.data.size(), SQLITE_STATIC);
  const int rc = sqlite3_step(insert_message_);
  sqlite3_reset(insert_message_);
  sqlite3_clear_bindings(insert_message_);
  if (rc != SQLITE_DONE) {
    // SQLITE_FULL rolls the transaction back; the file keeps the previous commit.
    in_txn_ = sqlite3_get_autocommit(db_) == 0;
    pending_ = 0;
    fail("cannot write message", rc);
  }
  ++pending_;
}

void BagWriter::add_gap(const GapRecord& g) {
  begin();
  sqlite3_bind_int64(insert_gap_, 1, g.topic_id);
  sqlite3_bind_text(insert_gap_, 2, g.writer_guid.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(insert_gap_, 3, static_cast<sqlite3_int64>(g.first_missing));
  sqlite3_bind_int64(insert_gap_, 4, static_cast<sqlite3_int64>(g.missing));
  sqlite3_bind_text(insert_gap_, 5, g.reason.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_int64(insert_gap_, 6, g.receive_ns);
  const int rc = sqlite3_step(insert_gap_);
  sqlite3_reset(insert_gap_);
  if (rc != SQLITE_DONE) {
    in_txn_ = sqlite3_get_autocommit(db_) == 0;
    fail("cannot write gap", rc);
  }
}

void BagWriter::set_meta(const std::string& key, const std::string& value) {
  begin();
  sqlite3_stmt* stmt = nullptr;
  sqlite3_prepare_v2(db_, "INSERT OR REPLACE INTO meta(key, value) VALUES(?,?)", -1, &stmt,
                     nullptr);
  sqlite3_bind_text(stmt, 1, key.c_str(), -1, SQLITE_TRANSIENT);
  sqlite3_bind_text(stmt, 2, value.c_str(), -1, SQLITE_TRANSIENT);
  const int rc = sqlite3_step(stmt);
  sqlite3_finalize(stmt);
  if (rc != SQLITE_DONE) {
    in_txn_ = sqlite3_get_autocommit(db_) == 0;
    fail("cannot write meta " + key, rc);
  }
}

void BagWriter::commit() {
  if (!in_txn_) return;
  const int rc = sqlite3_exec(db_, "COMMIT;", nullptr, nullptr, nullptr);
  if (rc != SQLITE_OK) {
    if (sqlite3_get_autocommit(db_) == 0) {
      sqlite3_exec(db_, "ROLLBACK;", nullptr, nullptr, nullptr);
    }
    in_txn_ = false;
    pending_ = 0;
    fail("cannot commit", rc);
  }
  in_txn_ = false;
  committed_ += pending_;
  pending_ = 0;
}

void BagWriter::close() {
  if (db_ == nullptr) return;
  sqlite3* db = db_;
  try {
    commit();
  } catch (...) {
    sqlite3_finalize(insert_message_);
    sqlite3_finalize(insert_gap_);
    sqlite3_close(db);
    db_ = nullptr;
    throw;
  }
  sqlite3_finalize(insert_message_);
  sqlite3_finalize(insert_gap_);
  insert_message_ = insert_gap_ = nullptr;
  // Back to one self-contained file; on a full disk this may fail, and the WAL (valid) stays.
  if (sqlite3_exec(db, "PRAGMA wal_checkpoint(TRUNCATE); PRAGMA journal_mode=DELETE;", nullptr,
                   nullptr, nullptr) != SQLITE_OK) {
    spdlog::warn("recorder: {}: cannot checkpoint the WAL ({}); the file stays in WAL mode",
                 path_.string(), sqlite3_errmsg(db));
  }
  sqlite3_close(db);
  db_ = nullptr;
}

std::uint64_t BagWriter::file_bytes() const {
  sqlite3_stmt* stmt = nullptr;
  std::uint64_t bytes = 0;
  if (sqlite3_prepare_v2(db_, "SELECT page_count * page_size FROM pragma_page_count(), "
                         "pragma_page_size()", -1, &stmt, nullptr) == SQLITE_OK &&
      sqlite3_step(stmt) == SQLITE_ROW) {
    bytes = static_cast<std::uint64_t>(sqlite3_column_int64(stmt, 0));
  }
  sqlite3_finalize(stmt);
  return bytes;
}

// ---- BagReader ----------------------------------------------------------------------------------

BagReader::BagReader(const std::filesystem::path& path, bool check) : path_(path) {
  const std::string name = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw BagFormatError(name + ": no such recording file");
  }
  // Look at the header ourselves first, so that a foreign file is never handed to SQLite.
  std::array<char, 16> magic{};
  {
    std::ifstream in(path, std::ios::binary);
    in.read(magic.data(), magic.size());
    if (in.gcount() != static_cast<std::streamsize>(magic.size()) ||
        std::memcmp(magic.data(), "SQLite format 3", 16) != 0) {
      throw BagFormatError(name + ": not an mmE-Loc recording (not an SQLite database)");
    }
  }
  const int rc = sqlite3_open_v2(name.c_str(), &db_, SQLITE_OPEN_READONLY | SQLITE_OPEN_NOMUTEX,
                                 nullptr);
  if (rc != SQLITE_OK) {
    const std::string what = db_ != nullptr ? sqlite3_errmsg(db_) : sqlite3_errstr(rc);
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagFormatError(name + ": cannot open: " + what);
  }
  try {
    std::map<std::string, std::string> m;
    try {
      m = meta();
    } catch (const BagFormatError& e) {
      const int code = sqlite3_errcode(db_) & 0xff;
      if (code == SQLITE_CORRUPT || code == SQLITE_NOTADB) {
        throw BagFormatError(name + ": corrupt recording: " + e.what());
      }
      throw BagFormatError(name + ": not an mmE-Loc recording (" + e.what() + ")");
    }
    if (m["format"] != kBagFormat) {
      throw BagFormatError(name + ": not an mmE-Loc recording (no format tag '" +
                           std::string(kBagFormat) + "')");
    }
    if (m["version"] != std::to_string(kBagVersion)) {
      throw BagFormatError(name + ": recording format version " + m["version"] +
                           " is not supported (this build reads version " +
                           std::to_string(kBagVersion) + ")");
    }
    if (check) {
      std::string report;
      try {
        Statement s(db_, "PRAGMA quick_check");
        while (s.step()) {
          report += (report.empty() ? "" : "; ") + s.text(0);
        }
      } catch (const BagFormatError& e) {
        report = e.what();
      }
      if (report != "ok") {
        throw BagFormatError(name + ": corrupt recording: " + report);
      }
    }
  } catch (const BagFormatError&) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw;
  } catch (const std::exception& e) {
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagFormatError(name + ": corrupt recording: " + e.what());
  }
}

BagReader::~BagReader() { sqlite3_close(db_); }

std::map<std::string, std::string> BagReader::meta() const {
  std::map<std::string, std::string> m;
  Statement s(db_, "SELECT key, value FROM meta");
  while (s.step()) m[s.text(0)] = s.text(1);
  return m;
}

std::vector<TopicRecord> BagReader::topics() const {
  std::vector<TopicRecord> out;
  std::map<std::int64_t, std::size_t> index;
  {
    Statement s(db_, "SELECT id, name, type_name, idl, qos, pad FROM topics ORDER BY id");
    while (s.step()) {
      TopicRecord t;
      t.id = s.i64(0);
      t.name = s.text(1);
      t.type_name = s.text(2);
      t.idl = s.text(3);
      t.qos = s.text(4);
      t.pad = s.text(5);
      index[t.id] = out.size();
      out.push_back(std::move(t));
    }
  }
  {
    Statement s(db_,
                "SELECT topic_id, count(*), sum(size), min(receive_ns), max(receive_ns) FROM "
                "messages GROUP BY topic_id");
    while (s.step()) {
      auto it = index.find(s.i64(0));
      if (it == index.end()) throw BagFormatError("message of an unknown topic");
      TopicRecord& t = out[it->second];
      t.message_count = static_cast<std::uint64_t>(s.i64(1));
      t.bytes = static_cast<std::uint64_t>(s.i64(2));
      t.first_receive_ns = s.i64(3);
      t.last_receive_ns = s.i64(4);
    }
  }
  {
    Statement s(db_, "SELECT topic_id, sum(missing) FROM gaps GROUP BY topic_id");
    while (s.step()) {
      if (auto it = index.find(s.i64(0)); it != index.end()) {
        out[it->second].missing = static_cast<std::uint64_t>(s.i64(1));
      }
    }
  }
  return out;
}

std::vector<GapRecord> BagReader::gaps() const {
  std::vector<GapRecord> out;
  Statement s(db_,
              "SELECT topic_id, writer_guid, first_missing, missing, reason, receive_ns FROM gaps "
              "ORDER BY id");
  while (s.step()) {
    GapRecord g;
    g.topic_id = s.i64(0);
    g.writer_guid = s.text(1);
    g.first_missing = static_cast<std::uint64_t>(s.i64(2));
    g.missing = static_cast<std::uint64_t>(s.i64(3));
    g.reason = s.text(4);
    g.receive_ns = s.i64(5);
    out.push_back(std::move(g));
  }
  return out;
}

void BagReader::for_each(const ReadFilter& filter,
                         const std::function<bool(const TopicRecord&, const MessageOut&)>& fn) const {
  const std::vector<TopicRecord> all = topics();
  std::map<std::int64_t, const TopicRecord*> selected;
  auto wanted = [](const std::vector<std::string>& list, const std::string& v) {
    if (list.empty()) return true;
    for (const auto& x : list)
      if (x == v) return true;
    return false;
  };
  std::string ids;
  for (const auto& t : all) {
    if (wanted(filter.topics, t.name) && wanted(filter.pads, t.pad)) {
      selected[t.id] = &t;
      ids += (ids.empty() ? "" : ",") + std::to_string(t.id);
    }
  }
  if (selected.empty()) return;
  std::string sql =
      "SELECT id, topic_id, source_ns, receive_ns, writer_seq, data FROM messages WHERE topic_id "
      "IN (" + ids + ")";
  if (filter.from_receive_ns) sql += " AND receive_ns >= " + std::to_string(*filter.from_receive_ns);
  if (filter.to_receive_ns) sql += " AND receive_ns < " + std::to_string(*filter.to_receive_ns);
  sql += " ORDER BY id";
  Statement s(db_, sql);
  while (s.step()) {
    MessageOut m;
    m.id = s.i64(0);
    m.topic_id = s.i64(1);
    m.source_ns = s.i64(2);
    m.receive_ns = s.i64(3);
    m.writer_seq = static_cast<std::uint64_t>(s.i64(4));
    const auto* blob = static_cast<const std::uint8_t*>(sqlite3_column_blob(s.get(), 5));
    m.data = {blob, static_cast<std::size_t>(sqlite3_column_bytes(s.get(), 5))};
    if (!fn(*selected.at(m.topic_id), m)) break;
  }
}

std::string BagReader::integrity_check() const {
  Statement s(db_, "PRAGMA integrity_check");
  std::string report;
  while (s.step()) report += (report.empty() ? "" : "; ") + s.text(0);
  return report;
}

}  // namespace mmeloc::recorder
