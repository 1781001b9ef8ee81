// Recorder throughput and cost.
//
// BM_BagWriteFullPadSecond: one second of a full pad (1 kHz event packets of 3000 events = 3 M ev/s,
// radar 200 Hz, measurements and locations 1 kHz, IMU 400 Hz) written into a bag and committed every
// 100 ms; the time per iteration is the storage cost of one second of data (below 1 s = keeps up).
//
// BM_RecordFullPadOverDds: mmeloc-recorder records the same pad published over DDS (shared memory)
// by mmeloc-test-recorder-feed for MMELOC_BENCH_SECONDS (default 10) seconds. Counters: lost
// (published minus recorded, all topics), cpu_cores (recorder CPU time over the publishing time),
// peak_rss_MiB (recorder VmHWM), payload_MBps. MMELOC_BENCH_RECORDER_BIN runs another
// mmeloc-recorder binary (e.g. a saved build from before a change, for a before/after comparison
// under the same load).
#include <benchmark/benchmark.h>
#include <signal.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mmeloc/recorder/bag.hpp"

extern char** environ;
namespace fs = std::filesystem;
namespace rec = mmeloc::recorder;

namespace {

struct Stream {
  const char* topic;
  double rate_hz;
  std::size_t bytes;  // typical serialised size
};
// Sizes as serialised by the feed: events 3000 x 8 B + header; the others a few hundred bytes.
const Stream kFullPad[] = {{"mmeloc/events", 1000, 24'200},
                           {"mmeloc/radar", 200, 260},
                           {"mmeloc/imu", 400, 172},
                           {"mmeloc/drone_measurement", 1000, 204},
                           {"mmeloc/drone_location", 1000, 248}};

fs::path scratch(const std::string& name) {
  fs::path p = fs::temp_directory_path() / "mmeloc-bench-rec-";
  p += std::to_string(getpid());
  p += "-";
  p += name;
  return p;
}

void BM_BagWriteFullPadSecond(benchmark::State& state) {
  const bool full_sync = state.range(0) != 0;
  const int page_size = static_cast<int>(state.range(1));
  const std::int64_t cache_bytes = state.range(2) << 20;  // 0: SQLite's default 2 MB
  std::vector<std::vector<std::uint8_t>> payloads;
  for (const auto& s : kFullPad) payloads.emplace_back(s.bytes, 0x42);
  int run = 0;
  for (auto _ : state) {
    state.PauseTiming();
    const fs::path file = scratch(std::to_string(run++)).replace_extension(".db3");
    fs::remove(file);
    state.ResumeTiming();
    {
      rec::BagWriter w(file, {.synchronous_full = full_sync, .max_page_count = 0,
                              .page_size = page_size, .cache_bytes = cache_bytes});
      std::vector<std::int64_t> ids;
      for (const auto& s : kFullPad) ids.push_back(w.add_topic({s.topic, "T", "", "", "A"}));
      std::vector<std::uint64_t> seq(std::size(kFullPad), 0);
      // 1 ms ticks over one second, a commit every 100 ms
      for (int tick = 0; tick < 1000; ++tick) {
        for (std::size_t k = 0; k < std::size(kFullPad); ++k) {
          while (static_cast<double>(seq[k]) * 1000.0 / kFullPad[k].rate_hz <= tick) {
            w.write({.topic_id = ids[k], .source_ns = tick * 1'000'000LL,
                     .receive_ns = tick * 1'000'000LL, .writer_seq = ++seq[k],
                     .data = payloads[k]});
          }
        }
        if (tick % 100 == 99) w.commit();
      }
      w.close();
    }
    state.PauseTiming();
    fs::remove(file);
    state.ResumeTiming();
  }
  std::size_t bytes = 0;
  for (const auto& s : kFullPad) bytes += static_cast<std::size_t>(s.rate_hz) * s.bytes;
  state.SetBytesProcessed(static_cast<std::int64_t>(bytes) * state.iterations());
}
BENCHMARK(BM_BagWriteFullPadSecond)->ArgNames({"fsync_per_commit", "page_size", "cache_MiB"})
    ->Args({1, 4096, 16})->Args({1, 16384, 16})->Args({0, 65536, 16})->Args({1, 65536, 0})
    ->Args({1, 65536, 1})->Args({1, 65536, 4})->Args({1, 65536, 16})
    ->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(5);

pid_t spawn(const std::vector<std::string>& argv) {
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = -1;
  if (posix_spawn(&pid, args[0], nullptr, nullptr, args.data(), environ) != 0) return -1;
  return pid;
}

double cpu_seconds(pid_t pid) {  // utime + stime of a live process
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string s((std::istreambuf_iterator<char>(in)), {});
  std::istringstream rest(s);
  rest.seekg(static_cast<std::streamoff>(s.rfind(')') + 2));  // after "pid (comm) "
  std::string field;
  unsigned long long utime = 0, stime = 0;
  for (int i = 3; i <= 15; ++i) {
    rest >> field;
    if (i == 14) utime = std::stoull(field);
    if (i == 15) stime = std::stoull(field);
  }
  return static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
}

double peak_rss_mib(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmHWM:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return 0;
}

void BM_RecordFullPadOverDds(benchmark::State& state) {
  const char* env = std::getenv("MMELOC_BENCH_SECONDS");
  const double seconds = env != nullptr ? std::atof(env) : 10.0;
  const std::string domain = std::to_string(getpid() % 200 + 10);
  const char* bin_env = std::getenv("MMELOC_BENCH_RECORDER_BIN");
  const std::string recorder_bin = bin_env != nullptr ? bin_env : MMELOC_RECORDER_BIN;
  const fs::path source = MMELOC_SOURCE_DIR;
  // The shipped pad file names its QoS file relative to the source tree.
  fs::current_path(source);
  for (auto _ : state) {
    const fs::path bag_file = scratch("dds.db3");
    const fs::path counts = scratch("counts.txt");
    fs::remove(bag_file);
    const pid_t recorder = spawn({recorder_bin, "record", "--config",
                                  (source / "config/recorder/recorder.yaml").string(), "-o", bag_file.string(),
                                  "--domain", domain, "--participant-profile",
                                  "mmeloc_participant_local"});
    const pid_t feed = spawn({MMELOC_RECORDER_FEED, "--domain", domain, "--duration",
                              std::to_string(seconds), "--events-per-packet", "3000",
                              "--events-hz", "1000", "--radar-hz", "200", "--imu-hz", "400",
                              "--measurement-hz", "1000", "--location-hz", "1000", "--tracks-hz",
                              "0", "--truth-hz", "0", "--counts-file", counts.string()});
    if (recorder < 0 || feed < 0) {
      state.SkipWithError("cannot start mmeloc-recorder / the feed");
      return;
    }
    const double cpu_before = cpu_seconds(recorder);
    int status = 0;
    waitpid(feed, &status, 0);
    const double cpu_after = cpu_seconds(recorder);
    const double rss = peak_rss_mib(recorder);
    kill(recorder, SIGTERM);
    int rec_status = 0;
    waitpid(recorder, &rec_status, 0);
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !WIFEXITED(rec_status) ||
        WEXITSTATUS(rec_status) != 0) {
      state.SkipWithError("feed or recorder failed");
      return;
    }
    std::map<std::string, std::uint64_t> published;
    {
      std::ifstream in(counts);
      std::string topic;
      std::uint64_t n = 0;
      while (in >> topic >> n) published[topic] = n;
    }
    std::uint64_t recorded = 0, sent = 0, bytes = 0;
    {
      rec::BagReader bag(bag_file, false);
      for (const auto& t : bag.topics()) {
        if (t.pad != "A" || !published.count(t.name)) continue;
        recorded += t.message_count;
        bytes += t.bytes;
      }
    }
    for (const auto& [t, n] : published) sent += n;
    state.counters["published"] = static_cast<double>(sent);
    state.counters["lost"] = static_cast<double>(sent - recorded);
    state.counters["cpu_cores"] = (cpu_after - cpu_before) / seconds;
    state.counters["peak_rss_MiB"] = rss;
    state.counters["payload_MBps"] = static_cast<double>(bytes) / seconds / 1e6;
    fs::remove(bag_file);
    fs::remove(counts);
  }
}
BENCHMARK(BM_RecordFullPadOverDds)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
