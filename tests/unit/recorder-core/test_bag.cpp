// The SQLite bag: what is written and committed is read back in order; uncommitted messages are
// not visible; a full disk is a clear error that leaves a valid file; foreign and damaged files are
// refused without being modified. Data is small and generated.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "mmeloc/recorder/bag.hpp"
#include "mmeloc/recorder/gap_tracker.hpp"
#include "mmeloc/test_support/scratch_dir.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

class Scratch : public mmeloc::test_support::ScratchDirTest {
 protected:
  Scratch() : ScratchDirTest("mmeloc-bag") {}
};

std::vector<std::uint8_t> payload(std::size_t n, std::uint8_t seed) {
  std::vector<std::uint8_t> p(n);
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(seed + i * 7);
  return p;
}

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

rec::TopicInfo topic(const std::string& name, const std::string& pad) {
  return {name, "mmeloc::msg::X", "struct X { long a; };", "estimate", pad};
}

std::int64_t count_rows(const fs::path& file) {
  sqlite3* db = nullptr;
  sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr);
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "SELECT count(*) FROM messages", -1, &s, nullptr);
  std::int64_t n = sqlite3_step(s) == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  sqlite3_close(db);
  return n;
}

TEST_F(Scratch, WrittenMessagesReadBackInArrivalOrderWithTopicsAndGaps) {
  // GIVEN two topics of two pads, interleaved messages and one recorded gap
  const fs::path file = dir_ / "a.db3";
  {
    rec::BagWriter w(file);
    const auto a = w.add_topic(topic("t/a", "A"));
    const auto b = w.add_topic(topic("t/a", "B"));
    for (int i = 0; i < 10; ++i) {
      const auto p = payload(100 + i, static_cast<std::uint8_t>(i));
      w.write({.topic_id = i % 3 == 0 ? b : a, .source_ns = 1000 + i, .receive_ns = 2000 + i,
               .writer_seq = static_cast<std::uint64_t>(i + 1), .data = p});
    }
    w.add_gap({.topic_id = a, .writer_guid = "01ff", .first_missing = 4, .missing = 2,
               .reason = "sequence_gap", .receive_ns = 2005});
    w.close();
  }
  // WHEN it is read
  rec::BagReader r(file);
  // THEN topics carry their counts, and messages come back in the order written
  const auto topics = r.topics();
  ASSERT_EQ(topics.size(), 2u);
  EXPECT_EQ(topics[0].pad, "A");
  EXPECT_EQ(topics[0].message_count, 6u);  // i = 1, 2, 4, 5, 7, 8
  EXPECT_EQ(topics[0].missing, 2u);
  EXPECT_EQ(topics[1].message_count, 4u);  // i = 0, 3, 6, 9
  EXPECT_EQ(topics[1].first_receive_ns, 2000);
  EXPECT_EQ(topics[1].last_receive_ns, 2009);
  EXPECT_EQ(topics[0].idl, "struct X { long a; };");
  int i = 0;
  r.for_each({}, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
    EXPECT_EQ(t.pad, i % 3 == 0 ? "B" : "A");
    EXPECT_EQ(m.source_ns, 1000 + i);
    EXPECT_EQ(m.writer_seq, static_cast<std::uint64_t>(i + 1));
    const auto p = payload(100 + i, static_cast<std::uint8_t>(i));
    EXPECT_TRUE(std::equal(m.data.begin(), m.data.end(), p.begin(), p.end()));
    ++i;
    return true;
  });
  EXPECT_EQ(i, 10);
  // AND filters by pad and time range select a subset
  int n = 0;
  rec::ReadFilter f;
  f.pads = {"A"};
  f.from_receive_ns = 2004;
  f.to_receive_ns = 2008;
  r.for_each(f, [&](const rec::TopicRecord&, const rec::MessageOut&) { return ++n, true; });
  EXPECT_EQ(n, 3);  // i = 4, 5, 7
  ASSERT_EQ(r.gaps().size(), 1u);
  EXPECT_EQ(r.gaps()[0].reason, "sequence_gap");
  EXPECT_EQ(r.meta().at("format"), "mmeloc-bag");
  EXPECT_EQ(r.integrity_check(), "ok");
  // AND a cleanly closed file is one file (no WAL left beside it)
  EXPECT_FALSE(fs::exists(file.string() + "-wal"));
}

TEST_F(Scratch, OnlyCommittedMessagesAreVisibleToAnotherConnection) {
  // GIVEN 5 committed messages and 3 more in the open transaction
  const fs::path file = dir_ / "b.db3";
  rec::BagWriter w(file);
  const auto t = w.add_topic(topic("t", "A"));
  const auto p = payload(64, 1);
  for (int i = 0; i < 5; ++i) w.write({.topic_id = t, .writer_seq = 1u + i, .data = p});
  w.commit();
  for (int i = 0; i < 3; ++i) w.write({.topic_id = t, .writer_seq = 6u + i, .data = p});
  // WHEN another connection reads the file: THEN it sees exactly the committed ones
  EXPECT_EQ(count_rows(file), 5);
  EXPECT_EQ(w.committed_messages(), 5u);
  EXPECT_EQ(w.pending_messages(), 3u);
}

TEST_F(Scratch, DiskFullIsAClearErrorAndLeavesAValidFileWithTheCommittedMessages) {
  // GIVEN a file limited to 64 pages (256 KiB with 4 KiB pages)
  const fs::path file = dir_ / "full.db3";
  std::uint64_t committed = 0;
  bool disk_full = false;
  {
    rec::BagWriter w(file, {.synchronous_full = false, .max_page_count = 64});
    const auto t = w.add_topic(topic("t", "A"));
    const auto p = payload(10'000, 3);
    // WHEN messages of 10 kB are committed in batches of 4 until it refuses
    try {
      for (int i = 0; i < 1000; ++i) {
        w.write({.topic_id = t, .writer_seq = 1u + i, .data = p});
        if (i % 4 == 3) w.commit();
      }
    } catch (const rec::BagError& e) {
      disk_full = e.disk_full();
      EXPECT_NE(std::string(e.what()).find("full"), std::string::npos) << e.what();
    }
    committed = w.committed_messages();
    w.close();
  }
  // THEN the error said "disk full", and the file is valid with the committed messages only
  EXPECT_TRUE(disk_full);
  EXPECT_GT(committed, 0u);
  EXPECT_EQ(committed % 4, 0u);
  rec::BagReader r(file);
  EXPECT_EQ(r.integrity_check(), "ok");
  EXPECT_EQ(r.topics()[0].message_count, committed);
}

TEST_F(Scratch, ForeignAndDamagedFilesAreRefusedWithoutModification) {
  const fs::path text = dir_ / "t.db3";
  std::ofstream(text) << "hello, not sqlite";
  const fs::path foreign = dir_ / "f.db3";
  {
    sqlite3* db = nullptr;
    sqlite3_open(foreign.c_str(), &db);
    sqlite3_exec(db, "CREATE TABLE meta(key, value);", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  const fs::path damaged = dir_ / "d.db3";
  {
    rec::BagWriter w(damaged);
    const auto t = w.add_topic(topic("t", "A"));
    const auto p = payload(3000, 9);
    for (int i = 0; i < 100; ++i) w.write({.topic_id = t, .writer_seq = 1u + i, .data = p});
    w.close();
    std::fstream f(damaged, std::ios::in | std::ios::out | std::ios::binary);
    // pages 2 to 4 (the first tables) of whatever page size the file has (header bytes 16-17)
    char size_bytes[2];
    f.seekg(16);
    f.read(size_bytes, 2);
    std::size_t page = (static_cast<std::uint8_t>(size_bytes[0]) << 8) | static_cast<std::uint8_t>(size_bytes[1]);
    if (page == 1) page = 65536;
    f.seekp(static_cast<std::streamoff>(page));
    const std::string junk(3 * page, '\x5c');
    f.write(junk.data(), static_cast<std::streamsize>(junk.size()));
  }
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {text, "not an SQLite database"},
      {foreign, "not an mmE-Loc recording"},
      {damaged, "corrupt"},
      {dir_ / "none.db3", "no such recording"}};
  for (const auto& [file, why] : cases) {
    const std::string before = fs::exists(file) ? read_bytes(file) : "";
    try {
      rec::BagReader r(file);
      ADD_FAILURE() << file << " was accepted";
    } catch (const rec::BagFormatError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    if (!before.empty()) {
      EXPECT_EQ(read_bytes(file), before) << file;
    }
  }
}

TEST_F(Scratch, AnExistingFileIsNeverOverwritten) {
  const fs::path file = dir_ / "x.db3";
  std::ofstream(file) << "keep me";
  EXPECT_THROW(rec::BagWriter w(file), rec::BagError);
  EXPECT_EQ(read_bytes(file), "keep me");
}

TEST(GapTracker, CountsMissingSequenceNumbersPerWriter) {
  rec::GapTracker g;
  EXPECT_EQ(g.observe(0, "w1", 5).missing, 0u);  // first sample seen: no gap (joined late)
  EXPECT_EQ(g.observe(0, "w1", 6).missing, 0u);
  const auto gap = g.observe(0, "w1", 9);
  EXPECT_EQ(gap.first_missing, 7u);
  EXPECT_EQ(gap.missing, 2u);
  EXPECT_EQ(g.observe(0, "w2", 100).missing, 0u);  // another writer has its own numbering
  EXPECT_EQ(g.observe(1, "w1", 1).missing, 0u);    // and another topic
  EXPECT_EQ(g.observe(0, "w1", 3).missing, 0u);    // writer restarted
  EXPECT_EQ(g.observe(0, "w1", 5).missing, 1u);
  EXPECT_EQ(g.missing(0), 3u);
  EXPECT_EQ(g.missing(1), 0u);
}

}  // namespace
