// mmeloc-recorder as a process: records what mmeloc-test-recorder-feed publishes, survives
// SIGKILL and a full disk with a valid file, refuses corrupt or foreign files without touching
// them, and replays a recording so that recording it again gives the same payloads in the same
// order. Isolation: a domain id from the process id, the loopback participant profile, and a
// scratch directory per test.
#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../dds/child_process.hpp"
#include "mmeloc/recorder/bag.hpp"
#include "mmeloc/recorder/cdr_header.hpp"
#include "mmeloc/recorder/trajectory.hpp"

namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;
using mmeloc::dds::test::ChildProcess;
using namespace std::chrono_literals;

namespace {

const std::vector<std::string> kDataTopics = {
    "mmeloc/events",        "mmeloc/radar",         "mmeloc/imu",          "mmeloc/drone_measurement",
    "mmeloc/object_tracks", "mmeloc/drone_location", "mmeloc/ground_truth"};
const std::vector<std::string> kReliableTopics = {"mmeloc/drone_measurement", "mmeloc/object_tracks",
                                                  "mmeloc/drone_location", "mmeloc/ground_truth"};

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class RecorderProcesses : public ::testing::Test {
 protected:
  void SetUp() override {
    domain_ = static_cast<int>(getpid() % 200) + 10;
    dir_ = fs::temp_directory_path() /
           ("mmeloc-recorder-" + std::to_string(getpid()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    config_ = dir_ / "recorder.yaml";
    write_config(config_, "[]");
  }
  void TearDown() override { fs::remove_all(dir_); }

  static void write_config(const fs::path& file, const std::string& topics) {
    std::ofstream(file) << "version: 1\n"
                           "record:\n"
                           "  pads: [\"*\"]\n"
                           "  topics: " << topics << "\n"
                           "  commit_interval_ms: 100\n"
                           "  queue_max_bytes: 268435456\n"
                           "  synchronous: normal\n"
                           "split:\n"
                           "  max_file_bytes: 0\n"
                           "  max_file_duration_s: 0\n"
                           "  disk_budget_bytes: 0\n";
  }

  std::vector<std::string> dds_args() const {
    return {"--domain", std::to_string(domain_), "--participant-profile", "mmeloc_participant_local"};
  }
  std::vector<std::string> recorder(std::vector<std::string> args, bool dds = false) const {
    args.insert(args.begin(), MMELOC_RECORDER_BIN);
    if (dds) {
      const auto d = dds_args();
      args.insert(args.end(), d.begin(), d.end());
    }
    return args;
  }
  std::vector<std::string> record(const fs::path& out, std::vector<std::string> extra = {}) const {
    std::vector<std::string> a = {"record", "--config", config_.string(), "-o", out.string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return recorder(a, true);
  }
  std::vector<std::string> feed(std::vector<std::string> extra) const {
    std::vector<std::string> a = {MMELOC_RECORDER_FEED, "--domain", std::to_string(domain_),
                                  "--counts-file", (dir_ / "counts.txt").string()};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }
  std::map<std::string, std::uint64_t> feed_counts() const {
    std::map<std::string, std::uint64_t> c;
    std::ifstream in(dir_ / "counts.txt");
    std::string topic;
    std::uint64_t n = 0;
    while (in >> topic >> n) c[topic] = n;
    return c;
  }
  static int run(const std::vector<std::string>& argv, std::chrono::milliseconds timeout = 60s) {
    ChildProcess p(argv);
    auto code = p.wait_for_exit(timeout);
    return code ? *code : p.terminate(5s);
  }

  /// Per (topic, pad): the payloads in arrival order.
  static std::map<std::pair<std::string, std::string>, std::vector<std::string>> payloads(
      const fs::path& bag_file, const std::vector<std::string>& topics = {}) {
    rec::BagReader bag(bag_file);
    std::map<std::pair<std::string, std::string>, std::vector<std::string>> out;
    rec::ReadFilter f;
    f.topics = topics;
    bag.for_each(f, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
      out[{t.name, t.pad}].emplace_back(reinterpret_cast<const char*>(m.data.data()), m.data.size());
      return true;
    });
    return out;
  }

  /// Header.seq of every message of `topic`, in arrival order.
  static std::vector<std::uint64_t> seqs(const fs::path& bag_file, const std::string& topic) {
    rec::BagReader bag(bag_file);
    std::vector<std::uint64_t> s;
    rec::ReadFilter f;
    f.topics = {topic};
    bag.for_each(f, [&](const rec::TopicRecord&, const rec::MessageOut& m) {
      const auto h = rec::decode_header(m.data);
      EXPECT_TRUE(h.has_value());
      if (h) s.push_back(h->seq);
      return true;
    });
    return s;
  }

  /// Waits (checking every 50 ms, at most `timeout`) until another connection sees `n` committed
  /// messages in `file`.
  static bool wait_for_committed(const fs::path& file, std::int64_t n,
                                 std::chrono::milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      sqlite3* db = nullptr;
      std::int64_t count = 0;
      if (fs::exists(file) &&
          sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READONLY, nullptr) == SQLITE_OK) {
        sqlite3_busy_timeout(db, 1000);
        sqlite3_stmt* s = nullptr;
        if (sqlite3_prepare_v2(db, "SELECT count(*) FROM messages", -1, &s, nullptr) == SQLITE_OK &&
            sqlite3_step(s) == SQLITE_ROW) {
          count = sqlite3_column_int64(s, 0);
        }
        sqlite3_finalize(s);
      }
      sqlite3_close(db);
      if (count >= n) return true;
      std::this_thread::sleep_for(50ms);
    }
    return false;
  }

  static std::string integrity_after_recovery(const fs::path& file) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open_v2(file.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
    std::string report;
    sqlite3_exec(
        db, "PRAGMA integrity_check",
        [](void* r, int, char** v, char**) {
          *static_cast<std::string*>(r) += v[0] != nullptr ? v[0] : "";
          return 0;
        },
        &report, nullptr);
    sqlite3_close(db);
    return report;
  }

  int domain_ = 0;
  fs::path dir_;
  fs::path config_;
};

TEST_F(RecorderProcesses, RecordsEveryReliableSampleAndAccountsForEveryLostSensorSample) {
  // GIVEN a recorder on every pad and a feed publishing pad A for one second
  const fs::path bag_file = dir_ / "run.db3";
  ChildProcess recorder_proc(record(bag_file));
  ASSERT_EQ(run(feed({"--duration", "1.0", "--health"})), 0);
  // WHEN the recorder is stopped by SIGTERM
  ASSERT_EQ(recorder_proc.terminate(20s), 0);
  // THEN every reliable sample is in the file, in order, and every sensor sample is either in the
  // file or counted missing between the first and the last one received
  const auto counts = feed_counts();
  ASSERT_EQ(counts.size(), kDataTopics.size());
  rec::BagReader bag(bag_file);
  std::map<std::string, rec::TopicRecord> by_name;
  for (const auto& t : bag.topics()) {
    if (t.pad == "A") by_name[t.name] = t;
  }
  for (const auto& topic : kReliableTopics) {
    const auto s = seqs(bag_file, topic);
    ASSERT_EQ(s.size(), counts.at(topic)) << topic;
    for (std::size_t i = 0; i < s.size(); ++i) ASSERT_EQ(s[i], i) << topic;
    EXPECT_EQ(by_name.at(topic).missing, 0u) << topic;
  }
  for (const std::string topic : {"mmeloc/events", "mmeloc/radar", "mmeloc/imu"}) {
    const auto s = seqs(bag_file, topic);
    ASSERT_FALSE(s.empty()) << topic;
    EXPECT_EQ(s.size() + by_name.at(topic).missing, s.back() - s.front() + 1) << topic;
    EXPECT_LE(s.back() + 1, counts.at(topic)) << topic;
  }
  EXPECT_EQ(by_name.at("mmeloc/drone_location").type_name, "mmeloc::msg::DroneLocation");
  EXPECT_NE(by_name.at("mmeloc/drone_location").idl.find("struct DroneLocation"), std::string::npos);
  EXPECT_NE(by_name.at("mmeloc/drone_location").idl.find("struct Header"), std::string::npos);
  EXPECT_EQ(by_name.at("mmeloc/drone_location").qos, "estimate");
  EXPECT_EQ(by_name.at("mmeloc/events").qos, "sensor_stream_large");
  EXPECT_EQ(by_name.count("mmeloc/health"), 1u);  // the feed's health, keyed reader
  EXPECT_EQ(bag.integrity_check(), "ok");
  // info reads it
  EXPECT_EQ(run(recorder({"info", bag_file.string()})), 0);
}

TEST_F(RecorderProcesses, SigkillWhileRecordingKeepsAValidFileWithEveryCommittedMessage) {
  // GIVEN a recorder taking a full-rate pad (3 M ev/s in 1 kHz packets, 1 kHz estimates)
  const fs::path bag_file = dir_ / "killed.db3";
  ChildProcess recorder_proc(record(bag_file));
  ChildProcess feed_proc(feed({"--duration", "8", "--events-per-packet", "3000", "--events-hz",
                               "1000", "--radar-hz", "200", "--imu-hz", "400", "--measurement-hz",
                               "1000", "--location-hz", "1000", "--truth-hz", "200"}));
  // WHEN it is killed with SIGKILL in the middle, once it has committed 2000 messages
  ASSERT_TRUE(wait_for_committed(bag_file, 2000, 60s));
  kill(recorder_proc.pid(), SIGKILL);
  ASSERT_EQ(recorder_proc.wait_for_exit(10s).value_or(-1), 128 + SIGKILL);
  // THEN the file opens, passes the integrity check, and each reliable topic holds an unbroken run
  // of samples from the first: every commit is complete, none half-written
  ASSERT_EQ(integrity_after_recovery(bag_file), "ok");
  for (const auto& topic : kReliableTopics) {
    const auto s = seqs(bag_file, topic);
    ASSERT_GT(s.size(), 10u) << topic;
    for (std::size_t i = 0; i < s.size(); ++i) ASSERT_EQ(s[i], s.front() + i) << topic;
  }
  EXPECT_GT(seqs(bag_file, "mmeloc/events").size(), 10u);
}

TEST_F(RecorderProcesses, DiskFullStopsTheRecordingCleanlyWithAValidFile) {
  // GIVEN a recorder whose file may not grow beyond 160 pages of 64 KiB (10 MiB)
  const fs::path bag_file = dir_ / "full.db3";
  ChildProcess recorder_proc(record(bag_file, {"--max-page-count", "160"}));
  ChildProcess feed_proc(feed({"--duration", "20", "--events-per-packet", "3000", "--events-hz",
                               "1000", "--location-hz", "1000"}));
  // WHEN the pad fills it: THEN the recorder stops on its own with a runtime error
  EXPECT_EQ(recorder_proc.wait_for_exit(60s).value_or(-1), 1);
  // AND the file is valid, readable, and holds unbroken runs of what was committed
  EXPECT_EQ(integrity_after_recovery(bag_file), "ok");
  const auto s = seqs(bag_file, "mmeloc/drone_location");
  ASSERT_FALSE(s.empty());
  for (std::size_t i = 0; i < s.size(); ++i) ASSERT_EQ(s[i], s.front() + i);
  EXPECT_EQ(run(recorder({"info", bag_file.string()})), 0);
}

TEST_F(RecorderProcesses, CorruptOrForeignFilesAreRefusedWithoutBeingModified) {
  // GIVEN a text file, a foreign SQLite database, a missing file and a damaged recording
  const fs::path text = dir_ / "notes.db3";
  std::ofstream(text) << "not a recording\n";
  const fs::path foreign = dir_ / "foreign.db3";
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(foreign.c_str(), &db), SQLITE_OK);
    sqlite3_exec(db, "CREATE TABLE x(a); INSERT INTO x VALUES(1);", nullptr, nullptr, nullptr);
    sqlite3_close(db);
  }
  const fs::path damaged = dir_ / "damaged.db3";
  {
    rec::BagWriter w(damaged);
    const auto t = w.add_topic({"mmeloc/imu", "mmeloc::msg::ImuSample", "idl", "sensor_stream", "A"});
    std::vector<std::uint8_t> payload(3000, 0x5a);
    for (int i = 0; i < 200; ++i) {
      w.write({.topic_id = t, .source_ns = i, .receive_ns = i, .writer_seq = 1u + i, .data = payload});
    }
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
  for (const fs::path& file : {text, foreign, damaged, dir_ / "missing.db3"}) {
    const std::string before = fs::exists(file) ? read_bytes(file) : "";
    // WHEN info, replay and export are given it: THEN each exits 3 (unusable input)
    EXPECT_EQ(run(recorder({"info", file.string()})), 3) << file;
    EXPECT_EQ(run(recorder({"replay", file.string()}, true)), 3) << file;
    const fs::path out = dir_ / "out.mcap";
    EXPECT_EQ(run(recorder({"export", file.string(), "--format", "mcap", "-o", out.string()})), 3)
        << file;
    EXPECT_EQ(run(recorder({"export", file.string(), "--format", "tum", "-o", out.string()})), 3)
        << file;
    // AND nothing was written: the file is byte for byte the same, no output appeared
    EXPECT_FALSE(fs::exists(out)) << file;
    if (!before.empty()) {
      EXPECT_EQ(read_bytes(file), before) << file;
    }
    EXPECT_FALSE(fs::exists(file.string() + "-wal")) << file;
  }
}

TEST_F(RecorderProcesses, RecordReplayRecordGivesTheSamePayloadsInTheSameOrder) {
  // GIVEN a recording of pad A
  const fs::path first = dir_ / "first.db3";
  write_config(config_, "[mmeloc/events, mmeloc/radar, mmeloc/imu, mmeloc/drone_measurement, "
                        "mmeloc/object_tracks, mmeloc/drone_location, mmeloc/ground_truth]");
  {
    ChildProcess r(record(first));
    ASSERT_EQ(run(feed({"--duration", "1.0"})), 0);
    ASSERT_EQ(r.terminate(20s), 0);
  }
  // WHEN it is replayed (real time, once a recorder listens) and recorded again
  const fs::path second = dir_ / "second.db3";
  {
    ChildProcess r(record(second));
    ASSERT_EQ(run(recorder({"replay", first.string(), "--wait-subscribers", "1"}, true)), 0);
    ASSERT_EQ(r.terminate(20s), 0);
  }
  // THEN both recordings hold the same payloads, topic by topic, in the same order
  const auto a = payloads(first);
  const auto b = payloads(second);
  ASSERT_EQ(a.size(), kDataTopics.size());
  for (const auto& [key, list] : a) {
    ASSERT_EQ(b.count(key), 1u) << key.first;
    EXPECT_EQ(b.at(key).size(), list.size()) << key.first;
    EXPECT_TRUE(b.at(key) == list) << key.first;
  }
}

TEST_F(RecorderProcesses, ReplayIntoAnotherPadRewritesPartitionAndHeader) {
  // GIVEN a recording of pad A's locations
  write_config(config_, "[mmeloc/drone_location]");
  const fs::path first = dir_ / "a.db3";
  {
    ChildProcess r(record(first));
    ASSERT_EQ(run(feed({"--duration", "0.5", "--only", "mmeloc/drone_location"})), 0);
    ASSERT_EQ(r.terminate(20s), 0);
  }
  // WHEN it is replayed as fast as the subscriber takes it into pad B, recorded from pad B only
  const fs::path second = dir_ / "b.db3";
  {
    ChildProcess r(record(second, {"--pads", "B"}));
    ASSERT_EQ(run(recorder({"replay", first.string(), "--rate", "fast", "--remap-pad", "B",
                            "--wait-subscribers", "1"}, true)), 0);
    ASSERT_EQ(r.terminate(20s), 0);
  }
  // THEN the second recording has the same samples as pad B's, with Header.pad_id "B"
  rec::BagReader a(first), b(second);
  ASSERT_EQ(b.topics().size(), 1u);
  EXPECT_EQ(b.topics()[0].pad, "B");
  EXPECT_EQ(b.topics()[0].message_count, a.topics()[0].message_count);
  const auto sa = seqs(first, "mmeloc/drone_location");
  const auto sb = seqs(second, "mmeloc/drone_location");
  EXPECT_EQ(sa, sb);
  b.for_each({}, [](const rec::TopicRecord&, const rec::MessageOut& m) {
    EXPECT_EQ(rec::decode_header(m.data).value().pad_id, "B");
    return true;
  });
}

TEST_F(RecorderProcesses, TumExportOfARecordingMatchesWhatWasPublished) {
  // GIVEN a recording of the feed's locations: sample i at stamp 1 s + i * 10 ms, position
  // (0.1 t, -0.2 t, 5 - t) with t = i * 1e-3 s (feed formula), no orientation
  write_config(config_, "[mmeloc/drone_location, mmeloc/ground_truth]");
  const fs::path bag_file = dir_ / "traj.db3";
  {
    ChildProcess r(record(bag_file));
    ASSERT_EQ(run(feed({"--duration", "0.5", "--only", "mmeloc/drone_location",
                        "mmeloc/ground_truth"})),
              0);
    ASSERT_EQ(r.terminate(20s), 0);
  }
  const fs::path tum = dir_ / "traj.tum";
  const fs::path truth = dir_ / "truth.tum";
  const fs::path csv = dir_ / "traj.csv";
  ASSERT_EQ(run(recorder({"export", bag_file.string(), "--format", "tum", "-o", tum.string()})), 0);
  ASSERT_EQ(run(recorder({"export", bag_file.string(), "--format", "tum", "--topics",
                          "mmeloc/ground_truth", "-o", truth.string()})), 0);
  ASSERT_EQ(run(recorder({"export", bag_file.string(), "--format", "trajectory-csv", "-o",
                          csv.string()})), 0);
  std::ifstream in(tum);
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "1.000000000 0.000000000 -0.000000000 5.000000000 0.000000000 0.000000000 "
                  "0.000000000 1.000000000");
  ASSERT_TRUE(std::getline(in, line));
  EXPECT_EQ(line, "1.010000000 0.000100000 -0.000200000 4.999000000 0.000000000 0.000000000 "
                  "0.000000000 1.000000000");
  std::ifstream in2(tum);
  const auto poses = rec::read_tum(in2);
  EXPECT_EQ(poses.size(), feed_counts().at("mmeloc/drone_location"));
  // The feed's ground truth is the same curve sampled at 50 Hz (stamp 1 s + i * 20 ms): location
  // i and truth j share a stamp when i = 2 j, but truth j is at t = j * 1e-3 and location i at
  // t = 2 j * 1e-3, so each matched pair is off by j * 1e-3 * |(0.1, -0.2, -1)|.
  std::ifstream in3(truth);
  const auto ref = rec::read_tum(in3);
  ASSERT_FALSE(ref.empty());
  EXPECT_EQ(ref[0].q_xyzw[3], 1.0);
  const auto err = rec::position_error(poses, ref, 1);
  EXPECT_EQ(err.matched, ref.size());
  double sum = 0;
  for (std::size_t j = 0; j < ref.size(); ++j) {
    const double d = static_cast<double>(j) * 1e-3 * std::sqrt(0.01 + 0.04 + 1.0);
    sum += d * d;
  }
  EXPECT_NEAR(err.rmse_m, std::sqrt(sum / static_cast<double>(ref.size())), 1e-6);
  std::ifstream in4(csv);
  ASSERT_TRUE(std::getline(in4, line));
  EXPECT_EQ(line, "stamp_ns,pad_id,seq,track_id,x_W,y_W,z_W,vx_W,vy_W,vz_W,status,window_size");
  ASSERT_TRUE(std::getline(in4, line));
  EXPECT_EQ(line, "1000000000,A,0,1,0,-0,5,0,0,0,1,0");
}

}  // namespace
