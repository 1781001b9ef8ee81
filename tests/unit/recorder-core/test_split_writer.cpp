// Splitting a recording into numbered files by size or duration, and the disk budget that removes
// the oldest file first.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>

#include "mmeloc/recorder/bag.hpp"
#include "mmeloc/recorder/split_writer.hpp"
#include "mmeloc/test_support/scratch_dir.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

class SplitScratch : public mmeloc::test_support::ScratchDirTest {
 protected:
  SplitScratch() : ScratchDirTest("mmeloc-split") {}
};

const rec::TopicInfo kTopic{"t", "mmeloc::msg::X", "struct X { long a; };", "estimate", "A"};

TEST_F(SplitScratch, SizeLimitStartsNumberedFilesEachHoldingItsTopicsAndMessages) {
  // GIVEN files of at most 1 MiB and 100 messages of 50 kB (5 MB), committed every 5 messages
  rec::SplitOptions o;
  o.output = dir_ / "run.db3";
  o.max_file_bytes = 1 << 20;
  o.bag.synchronous_full = false;
  std::vector<fs::path> files;
  {
    rec::SplitWriter w(o);
    const auto t = w.add_topic(kTopic);
    const std::vector<std::uint8_t> p(50'000, 1);
    for (int i = 0; i < 100; ++i) {
      w.write(t, {.receive_ns = i, .writer_seq = 1u + i, .data = p});
      if (i % 5 == 4) w.commit();
    }
    w.close();
    files = w.files();
    EXPECT_EQ(w.committed_messages(), 100u);
  }
  // THEN there are several files run_0000.db3, run_0001.db3, ..., each a complete recording, and
  // together they hold the 100 messages in order
  ASSERT_GE(files.size(), 4u);
  EXPECT_EQ(files[0].filename(), "run_0000.db3");
  EXPECT_EQ(files[1].filename(), "run_0001.db3");
  std::uint64_t total = 0;
  std::int64_t next = 0;
  for (const auto& f : files) {
    rec::BagReader r(f);
    ASSERT_EQ(r.topics().size(), 1u);
    EXPECT_EQ(r.topics()[0].name, "t");
    r.for_each({}, [&](const rec::TopicRecord&, const rec::MessageOut& m) {
      EXPECT_EQ(m.receive_ns, next++);
      return true;
    });
    total += r.topics()[0].message_count;
    // a file may end up to one commit (5 x 50 kB) beyond the limit
    EXPECT_LE(fs::file_size(f), (1u << 20) + 5 * 50'000u + 64 * 1024u) << f;
  }
  EXPECT_EQ(total, 100u);
}

TEST_F(SplitScratch, DurationLimitStartsANewFile) {
  rec::SplitOptions o;
  o.output = dir_ / "d.db3";
  o.max_file_duration_ns = 1'000'000'000;
  o.bag.synchronous_full = false;
  rec::SplitWriter w(o);
  const auto t = w.add_topic(kTopic);
  const std::vector<std::uint8_t> p(10, 1);
  // 3 s of receive time, one message per 100 ms, a commit after each
  for (int i = 0; i < 30; ++i) {
    w.write(t, {.receive_ns = i * 100'000'000LL, .writer_seq = 1u + i, .data = p});
    w.commit();
  }
  w.close();
  EXPECT_EQ(w.files().size(), 3u);  // [0, 1.0], [1.1, 2.1], [2.2, 2.9]
}

TEST_F(SplitScratch, DiskBudgetRemovesTheOldestFilesFirst) {
  // GIVEN 1 MiB files under a 3 MiB budget and 8 MB of messages
  rec::SplitOptions o;
  o.output = dir_ / "b.db3";
  o.max_file_bytes = 1 << 20;
  o.disk_budget_bytes = 3 << 20;
  o.bag.synchronous_full = false;
  rec::SplitWriter w(o);
  const auto t = w.add_topic(kTopic);
  const std::vector<std::uint8_t> p(100'000, 2);
  for (int i = 0; i < 80; ++i) {
    w.write(t, {.receive_ns = i, .writer_seq = 1u + i, .data = p});
    if (i % 2 == 1) w.commit();
  }
  w.close();
  // THEN the oldest files are gone, the newest kept, and the rest fits the budget
  EXPECT_GT(w.files_removed(), 0u);
  EXPECT_FALSE(fs::exists(dir_ / "b_0000.db3"));
  std::uint64_t total = 0;
  for (const auto& f : w.files()) total += rec::bag_disk_bytes(f);
  EXPECT_LE(total, 3u << 20);
  std::size_t on_disk = 0;
  for (const auto& e : fs::directory_iterator(dir_)) on_disk += e.path().extension() == ".db3";
  EXPECT_EQ(on_disk, w.files().size());
  // the newest file holds the last message
  rec::BagReader last(w.files().back());
  std::int64_t last_receive = -1;
  last.for_each({}, [&](const rec::TopicRecord&, const rec::MessageOut& m) {
    last_receive = m.receive_ns;
    return true;
  });
  EXPECT_EQ(last_receive, 79);
}

TEST_F(SplitScratch, InconsistentBudgetOptionsAreRefused) {
  rec::SplitOptions o;
  o.output = dir_ / "x.db3";
  o.disk_budget_bytes = 10 << 20;  // no split size
  EXPECT_THROW(rec::SplitWriter w(o), std::invalid_argument);
  o.max_file_bytes = 8 << 20;  // budget below two files
  EXPECT_THROW(rec::SplitWriter w(o), std::invalid_argument);
}

}  // namespace
