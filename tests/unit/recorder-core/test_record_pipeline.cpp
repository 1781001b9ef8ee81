// The recorder's queue between reception and storage when the storage is slower than the input:
// memory stays within the configured bound, every sample is either committed or dropped and
// counted, the drops are in the recording as recorder_overflow gap rows with the same totals, the
// status says "dropping" while it drops, and the file stays valid. The storage is slowed with the
// pipeline's test-only commit hook, which holds each commit until the test has pushed a given
// amount of input: a disk that takes as long to commit as that input takes to arrive. No timing
// is asserted: the expectations are counts the test computes itself.
#include <gtest/gtest.h>
#include <unistd.h>

#include <condition_variable>
#include <filesystem>
#include <map>
#include <mutex>
#include <thread>

#include "mmeloc/recorder/record_pipeline.hpp"
#include "mmeloc/recorder/recording.hpp"
#include "mmeloc/test_support/scratch_dir.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

class PipelineScratch : public mmeloc::test_support::ScratchDirTest {
 protected:
  PipelineScratch() : ScratchDirTest("mmeloc-pipeline") {}
};

/// A payload that starts like every mmE-Loc sample (CDR little endian, Header.pad_id first), then
/// `size` bytes in all filled with `fill`.
std::vector<std::uint8_t> payload(const std::string& pad, std::size_t size, std::uint8_t fill) {
  std::vector<std::uint8_t> b = {0x00, 0x01, 0x00, 0x00};
  const auto n = static_cast<std::uint32_t>(pad.size() + 1);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<std::uint8_t>(n >> (8 * i)));
  b.insert(b.end(), pad.begin(), pad.end());
  b.push_back(0);
  b.resize(size, fill);
  return b;
}

rec::TopicInfo topic(const std::string& name) {
  return {name, "mmeloc::msg::X", "struct X { long a; };", "sensor_stream", ""};
}

std::array<std::uint8_t, 16> guid(std::uint8_t id) {
  std::array<std::uint8_t, 16> g{};
  g[0] = id;
  g[15] = 3;
  return g;
}

/// The test's slow disk: each commit waits until the input side says it has pushed its share.
struct Gate {
  std::mutex m;
  std::condition_variable cv;
  std::uint64_t commits = 0;  // commits begun
  std::uint64_t rounds = 0;   // rounds of input pushed
  bool open = false;          // no more holding
};

TEST_F(PipelineScratch, StalledStorageDropsExactlyWhatExceedsTheBoundAndRecordsTheDrops) {
  // GIVEN a 1 MiB queue whose storage does not move at all: the writer thread is not started yet,
  // and once started, its commits are held until the test lets them go
  constexpr std::uint64_t kBound = 1 << 20;
  constexpr std::size_t kSize = 10'000;  // [B] per sample
  auto gate = std::make_shared<Gate>();
  rec::SplitWriter writer({.output = dir_ / "stalled.db3", .bag = {.synchronous_full = false}});
  std::vector<rec::PipelineStatus> statuses;
  std::mutex statuses_mutex;
  rec::RecordPipeline pipeline(
      writer,
      {.commit_interval = std::chrono::milliseconds(10), .queue_max_bytes = kBound,
       .test_only_before_commit =
           [gate](std::uint64_t) {
             std::unique_lock lock(gate->m);
             gate->cv.wait(lock, [&] { return gate->open; });
           }},
      [&](rec::PipelineStatus s, const std::string&) {
        std::lock_guard lock(statuses_mutex);
        statuses.push_back(s);
      });
  struct Opener {  // opens the gate however the test ends, before the pipeline stops
    std::shared_ptr<Gate> g;
    ~Opener() {
      {
        std::lock_guard lock(g->m);
        g->open = true;
      }
      g->cv.notify_all();
    }
  };
  const auto s = pipeline.add_stream(topic("t/events"), "Z");
  std::optional<Opener> opener(Opener{gate});

  // WHEN 300 samples of 10 kB arrive (3 MB) while nothing can be committed
  std::uint64_t accepted = 0, dropped = 0;
  bool dropping_seen = false;
  for (std::uint64_t seq = 1; seq <= 300; ++seq) {
    auto bytes = payload("A", kSize, static_cast<std::uint8_t>(seq));
    const bool ok = pipeline.push(s, bytes, {.source_ns = static_cast<std::int64_t>(seq),
                                             .receive_ns = static_cast<std::int64_t>(seq),
                                             .writer_seq = seq, .writer_guid = guid(1)});
    ok ? ++accepted : ++dropped;
    if (!ok) dropping_seen = dropping_seen || pipeline.status() == rec::PipelineStatus::kDropping;
    EXPECT_LE(pipeline.counters().queue_bytes, kBound);
  }
  // THEN exactly the samples that fit into the bound were taken (floor(1048576 / 10000) = 104),
  // the rest dropped, and the status said so while dropping
  EXPECT_EQ(accepted, 104u);
  EXPECT_EQ(dropped, 196u);
  EXPECT_TRUE(dropping_seen);
  EXPECT_EQ(pipeline.status(), rec::PipelineStatus::kDropping);
  EXPECT_LE(pipeline.counters().peak_queue_bytes, kBound);

  // AND once the storage moves (the writer starts; its commits held, so still dropping, then let
  // go), everything taken is committed and the drops are recorded
  pipeline.start();
  EXPECT_EQ(pipeline.status(), rec::PipelineStatus::kDropping);
  opener.reset();
  ASSERT_TRUE(pipeline.stop());
  const auto c = pipeline.counters();
  EXPECT_EQ(c.pushed, 300u);
  EXPECT_EQ(c.committed, 104u);
  EXPECT_EQ(c.dropped, 196u);
  EXPECT_EQ(c.pushed, c.committed + c.dropped);
  EXPECT_EQ(c.missing, 0u);  // our own drops are not counted again as sequence gaps
  {
    std::lock_guard lock(statuses_mutex);
    ASSERT_FALSE(statuses.empty());
    EXPECT_EQ(statuses.front(), rec::PipelineStatus::kDropping);
  }

  rec::Recording r(dir_ / "stalled.db3");
  EXPECT_EQ(r.integrity_check(), "ok");
  ASSERT_EQ(r.topics().size(), 1u);
  EXPECT_EQ(r.topics()[0].pad, "A");
  EXPECT_EQ(r.topics()[0].message_count, 104u);
  EXPECT_EQ(r.topics()[0].missing, 196u);
  std::uint64_t next = 1;
  r.for_each({}, [&](const rec::TopicRecord&, const rec::MessageOut& m) {
    EXPECT_EQ(m.writer_seq, next);
    EXPECT_EQ(m.data.size(), kSize);
    EXPECT_EQ(m.data.back(), static_cast<std::uint8_t>(next));
    ++next;
    return true;
  });
  EXPECT_EQ(next, 105u);
  std::uint64_t overflow = 0;
  for (const auto& g : r.gaps()) {
    EXPECT_EQ(g.reason, "recorder_overflow");
    overflow += g.missing;
  }
  EXPECT_EQ(overflow, 196u);
}

TEST_F(PipelineScratch, StorageSlowerThanTheInputStaysBoundedAndAccountsForEverySample) {
  // GIVEN a 1 MiB queue, and a storage whose every commit lasts as long as 2 MB of input takes to
  // arrive (the input thread pushes 200 samples of 10 kB in each commit): slower than the input
  constexpr std::uint64_t kBound = 1 << 20;
  constexpr int kRounds = 12;
  constexpr int kPerRound = 200;
  auto gate = std::make_shared<Gate>();
  rec::SplitWriter writer({.output = dir_ / "slow.db3", .bag = {.synchronous_full = false}});
  std::atomic<int> warn_reports{0};
  rec::RecordPipeline pipeline(
      writer,
      {.commit_interval = std::chrono::milliseconds(10), .queue_max_bytes = kBound,
       .test_only_before_commit =
           [gate](std::uint64_t) {
             std::unique_lock lock(gate->m);
             const std::uint64_t mine = ++gate->commits;
             gate->cv.notify_all();
             gate->cv.wait(lock, [&] { return gate->open || gate->rounds >= mine; });
           }},
      [&](rec::PipelineStatus s, const std::string&) {
        if (s == rec::PipelineStatus::kDropping) ++warn_reports;
      });
  // two topics, each from two pads (as two readers each would give), each reader its own writer
  const std::size_t streams[2] = {pipeline.add_stream(topic("t/events"), "Z"),
                                  pipeline.add_stream(topic("t/imu"), "Z")};
  pipeline.start();

  // WHEN the input thread pushes its rounds, one per commit
  std::map<std::pair<std::string, std::string>, std::uint64_t> accepted, dropped;  // (topic, pad)
  std::map<std::pair<std::string, std::string>, std::vector<std::uint64_t>> accepted_seqs;
  std::uint64_t seq[2][2] = {{0, 0}, {0, 0}};
  bool bound_kept = true, dropping_while_dropping = true;
  std::thread input([&] {
    for (int round = 1; round <= kRounds; ++round) {
      {
        std::unique_lock lock(gate->m);
        gate->cv.wait(lock, [&] { return gate->commits >= static_cast<std::uint64_t>(round); });
      }
      for (int i = 0; i < kPerRound; ++i) {
        const int k = i % 2;         // topic
        const int p = (i / 2) % 2;   // pad
        const std::string pad = p == 0 ? "A" : "B";
        const std::uint64_t n = ++seq[k][p];
        auto bytes = payload(pad, k == 0 ? 20'000 : 300, static_cast<std::uint8_t>(n));
        const bool ok = pipeline.push(
            streams[k], bytes,
            {.source_ns = static_cast<std::int64_t>(n), .receive_ns = static_cast<std::int64_t>(n),
             .writer_seq = n, .writer_guid = guid(static_cast<std::uint8_t>(10 + 2 * k + p))});
        const auto key = std::make_pair(std::string(k == 0 ? "t/events" : "t/imu"), pad);
        if (ok) {
          ++accepted[key];
          accepted_seqs[key].push_back(n);
        } else {
          ++dropped[key];
          // a commit is in progress (held), so the status cannot have recovered in between
          dropping_while_dropping = dropping_while_dropping &&
                                    pipeline.status() == rec::PipelineStatus::kDropping;
        }
        bound_kept = bound_kept && pipeline.counters().queue_bytes <= kBound;
      }
      {
        std::lock_guard lock(gate->m);
        gate->rounds = static_cast<std::uint64_t>(round);
      }
      gate->cv.notify_all();
    }
    std::lock_guard lock(gate->m);
    gate->open = true;
    gate->cv.notify_all();
  });
  input.join();
  ASSERT_TRUE(pipeline.stop());

  // THEN memory never went beyond the bound, and the books balance exactly
  const auto c = pipeline.counters();
  std::uint64_t total_accepted = 0, total_dropped = 0;
  for (const auto& [k, n] : accepted) total_accepted += n;
  for (const auto& [k, n] : dropped) total_dropped += n;
  EXPECT_TRUE(bound_kept);
  EXPECT_LE(c.peak_queue_bytes, kBound);
  EXPECT_EQ(c.pushed, static_cast<std::uint64_t>(kRounds * kPerRound));
  EXPECT_EQ(c.pushed, c.committed + c.dropped);
  EXPECT_EQ(c.committed, total_accepted);
  EXPECT_EQ(c.dropped, total_dropped);
  EXPECT_GT(total_dropped, 0u);  // each round brings 2 MB into a 1 MiB bound while nothing drains
  EXPECT_TRUE(dropping_while_dropping);
  EXPECT_GE(warn_reports.load(), 1);
  EXPECT_EQ(c.missing, 0u);

  // AND the recording holds per topic and pad exactly the accepted samples, in order, and gap rows
  // (recorder_overflow) totalling exactly the drops; the file passes the integrity check
  rec::Recording r(dir_ / "slow.db3");
  EXPECT_EQ(r.integrity_check(), "ok");
  std::map<std::pair<std::string, std::string>, std::vector<std::uint64_t>> recorded;
  r.for_each({}, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
    recorded[{t.name, t.pad}].push_back(m.writer_seq);
    return true;
  });
  EXPECT_EQ(recorded, accepted_seqs);
  std::map<std::pair<std::string, std::string>, std::uint64_t> overflow;
  std::map<std::int64_t, std::pair<std::string, std::string>> names;
  for (const auto& t : r.topics()) names[t.id] = {t.name, t.pad};
  for (const auto& g : r.gaps()) {
    EXPECT_EQ(g.reason, "recorder_overflow");
    overflow[names.at(g.topic_id)] += g.missing;
  }
  EXPECT_EQ(overflow, dropped);
}

}  // namespace
