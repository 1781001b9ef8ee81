// A split recording read as one: the numbered files found from the first file, the directory or
// the base name; topics merged with summed counts; messages file after file in order; a missing
// number reported as a gap in the set; clear errors when nothing or too much matches.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "mmeloc/recorder/recording.hpp"
#include "mmeloc/recorder/split_writer.hpp"
#include "mmeloc/test_support/scratch_dir.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

class RecordingScratch : public mmeloc::test_support::ScratchDirTest {
 protected:
  RecordingScratch() : ScratchDirTest("mmeloc-recording") {}

  /// 90 messages of 30 kB on two topics (receive_ns = index) into 256 KiB files of 4 KiB pages.
  std::vector<fs::path> write_split(const std::string& stem) {
    rec::SplitOptions o;
    o.output = dir_ / (stem + ".db3");
    o.max_file_bytes = 256 << 10;
    o.bag.synchronous_full = false;
    o.bag.page_size = 4096;
    rec::SplitWriter w(o);
    const auto a = w.add_topic({"t/a", "mmeloc::msg::X", "idl", "estimate", "A"});
    const auto b = w.add_topic({"t/b", "mmeloc::msg::Y", "idl", "estimate", "A"});
    const std::vector<std::uint8_t> p(30'000, 7);
    for (int i = 0; i < 90; ++i) {
      w.write(i % 3 == 0 ? b : a,
              {.receive_ns = i, .writer_seq = static_cast<std::uint64_t>(i + 1), .data = p});
      if (i % 4 == 3) w.commit();
    }
    w.close();
    return w.files();
  }

};

TEST_F(RecordingScratch, TheFirstFileTheDirectoryAndTheBaseNameGiveTheWholeSetInOrder) {
  // GIVEN a recording split into several numbered files
  const auto files = write_split("run");
  ASSERT_GE(files.size(), 3u);
  for (const fs::path& given : {files.front(), dir_, dir_ / "run.db3", dir_ / "run"}) {
    // WHEN it is opened from any of these
    rec::Recording r(given);
    // THEN every file is read, in numbering order, as one recording
    EXPECT_EQ(r.files().files, files) << given;
    EXPECT_TRUE(r.files().split);
    EXPECT_TRUE(r.files().missing_files.empty());
    // topics in order of first appearance: message 0 is on t/b
    ASSERT_EQ(r.topics().size(), 2u);
    EXPECT_EQ(r.topics()[0].name, "t/b");
    EXPECT_EQ(r.topics()[0].message_count, 30u);  // i % 3 == 0
    EXPECT_EQ(r.topics()[0].first_receive_ns, 0);
    EXPECT_EQ(r.topics()[0].last_receive_ns, 87);
    EXPECT_EQ(r.topics()[1].name, "t/a");
    EXPECT_EQ(r.topics()[1].message_count, 60u);
    EXPECT_EQ(r.topics()[1].first_receive_ns, 1);
    EXPECT_EQ(r.topics()[1].last_receive_ns, 89);
    std::int64_t next = 0;
    r.for_each({}, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
      EXPECT_EQ(m.receive_ns, next);
      EXPECT_EQ(t.name, next % 3 == 0 ? "t/b" : "t/a");
      EXPECT_EQ(m.topic_id, t.id);
      ++next;
      return true;
    });
    EXPECT_EQ(next, 90);
    EXPECT_EQ(r.integrity_check(), "ok");
    for (const auto& f : files) {
      EXPECT_NE(r.describe().find(f.string()), std::string::npos) << r.describe();
    }
  }
  // AND a later file gives the set from that file on
  rec::Recording later(files[1]);
  EXPECT_EQ(later.files().files, std::vector<fs::path>(files.begin() + 1, files.end()));
  EXPECT_EQ(later.files().first_index, 1);
}

TEST_F(RecordingScratch, AMissingFileInTheMiddleIsAGapInTheSetAndTheOthersAreRead) {
  // GIVEN a split recording whose second file is gone
  const auto files = write_split("run");
  ASSERT_GE(files.size(), 3u);
  std::uint64_t kept = 0;
  {
    rec::BagReader b(files[1]);
    for (const auto& t : b.topics()) kept += t.message_count;
  }
  fs::remove(files[1]);
  // WHEN it is opened: THEN the gap is named, and the files around it are read
  rec::Recording r(dir_);
  ASSERT_EQ(r.files().missing_files.size(), 1u);
  EXPECT_EQ(r.files().missing_files[0], files[1]);
  EXPECT_EQ(r.files().files.size(), files.size() - 1);
  EXPECT_NE(r.describe().find("missing:   " + files[1].string()), std::string::npos);
  std::uint64_t total = 0;
  for (const auto& t : r.topics()) total += t.message_count;
  EXPECT_EQ(total, 90u - kept);
}

TEST_F(RecordingScratch, NothingOrSeveralMatchingIsAClearError) {
  write_split("one");
  write_split("two");
  try {
    rec::Recording r(dir_);
    ADD_FAILURE() << "a directory with two recordings was accepted";
  } catch (const rec::BagFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("several split recordings"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("one_0000.db3"), std::string::npos) << e.what();
  }
  try {
    rec::Recording r(dir_ / "three.db3");
    ADD_FAILURE() << "a base name of nothing was accepted";
  } catch (const rec::BagFormatError& e) {
    EXPECT_NE(std::string(e.what()).find("no such recording file"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("three_0000.db3"), std::string::npos) << e.what();
  }
  // a single (not numbered) file is that file alone
  rec::BagWriter(dir_ / "single.db3").close();
  rec::Recording single(dir_ / "single.db3");
  EXPECT_FALSE(single.files().split);
  EXPECT_EQ(single.files().files.size(), 1u);
}

}  // namespace
