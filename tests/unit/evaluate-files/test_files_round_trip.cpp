// GIVEN 2 s of the indoor default written by the simulator as a pad's files (event slices as an
// EVT 3.0 RAW file, radar scans as a TI UART TLV capture, the IMU as CSV, the truth as TUM) WHEN
// evaluated by the file path THEN every event and scan written is read back, mmE-Loc locates the
// drone, and the command line writes the same table and JSON as `run`, with a bad file an input
// error naming it and its line.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "mmeloc/test_support/run_command.hpp"

#include "mmeloc/evaluate/file_inputs.hpp"
#include "mmeloc/evaluate/run.hpp"
#include "mmeloc/evaluate/run_files.hpp"
#include "mmeloc/evaluation/trajectory.hpp"
#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/uart_tlv_writer.hpp"
#include "mmeloc/scenario/imu.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"
#include "mmeloc/tracker_eval/evaluation.hpp"

namespace ev = mmeloc::evaluate;
namespace ed = mmeloc::event_driver;
namespace rd = mmeloc::radar_driver;
namespace fs = std::filesystem;

namespace {

constexpr double kSeconds = 2.0;
constexpr const char* kScenario = "config/scenarios/indoor_default.yaml";

constexpr double kInViewPx = 50.0;

struct Written {
  fs::path dir, events, radar, imu, truth;
  double start_s = 0.0;
  std::uint64_t slices = 0, events_n = 0, scans = 0, radar_points = 0, imu_n = 0;
  // ctest runs every test in a process of its own, two at a time: each process writes its own
  // folder, removed when it exits.
  ~Written() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

// Writes the files once per process, on the span where the drone is in view (as `run --in-view`
// finds it).
const Written& written() {
  static const Written w = [] {
    Written x;
    x.dir = fs::path(MMELOC_BINARY_DIR) / "testing" / "evaluate-files" /
            ("round_trip_" + std::to_string(::getpid()));
    fs::remove_all(x.dir);
    fs::create_directories(x.dir);
    x.events = x.dir / "events.raw";
    x.radar = x.dir / "radar.uart";
    x.imu = x.dir / "imu.csv";
    x.truth = x.dir / "truth.tum";

    const auto sc = mmeloc::scenario::load_scenario(kScenario);
    const mmeloc::scenario::World world(sc, sc.seed);
    mmeloc::tracker_eval::EvalOptions eo;
    eo.scenario_file = kScenario;
    eo.seconds = kSeconds;
    const double t0 = mmeloc::tracker_eval::find_in_view_window(eo, kSeconds, kInViewPx, 0.0,
                                                                world.duration_s() - kSeconds);
    x.start_s = t0 >= 0.0 ? t0 : 0.0;
    eo.start_s = x.start_s;
    const rd::ChirpConfig chirp = rd::load_chirp_config("config/radar/iwr1843_200hz.cfg");
    const auto period_ns = std::llround(chirp.frame_period_s * 1e9);
    const std::int64_t start_ns = std::llround(x.start_s * 1e9);
    ed::Evt3FileWriter events(x.events.string(), ed::Geometry{1280, 720});
    std::vector<std::uint8_t> uart;
    std::vector<ed::Event> sorted;
    mmeloc::tracker_eval::simulate_inputs(
        eo,
        [&](std::int64_t, std::int64_t, std::span<const ed::Event> ev) {
          ++x.slices;
          x.events_n += ev.size();
          sorted.assign(ev.begin(), ev.end());
          std::stable_sort(sorted.begin(), sorted.end(),
                           [](const auto& a, const auto& b) { return a.t_us < b.t_us; });
          events.write(sorted);
        },
        [&](std::int64_t stamp_ns, std::span<const rd::RadarPoint> pts) {
          ++x.scans;
          x.radar_points += pts.size();
          rd::RadarFrame f;
          // The simulated radar stamps frame k at start + k x period: the file keeps k.
          f.frame_number = static_cast<std::uint32_t>((stamp_ns - start_ns) / period_ns);
          f.points.assign(pts.begin(), pts.end());
          rd::append_uart_packet(f, uart);
        });
    events.close();
    std::ofstream(x.radar, std::ios::binary)
        .write(reinterpret_cast<const char*>(uart.data()),
               static_cast<std::streamsize>(uart.size()));

    // The IMU as mmeloc-world-sim publishes it (from scenario time 0, orientation included),
    // and the analytic truth at 1 kHz over the span.
    mmeloc::scenario::ImuSimulator imu(world);
    std::vector<mmeloc::optimizer::ImuSample> samples;
    const std::int64_t end_ns = start_ns + std::llround(kSeconds * 1e9);
    for (auto s = imu.next(); s.stamp_ns <= end_ns; s = imu.next()) {
      mmeloc::optimizer::ImuSample o;
      o.stamp_ns = s.stamp_ns;
      o.accel = s.accel_D;
      o.gyro = s.gyro_D;
      o.q_WD = world.drone_at_ns(s.stamp_ns).q_WD;
      samples.push_back(o);
    }
    x.imu_n = samples.size();
    std::ofstream imu_out(x.imu);
    ev::write_imu_csv(imu_out, samples);
    mmeloc::evaluation::Trajectory truth;
    for (std::int64_t t = start_ns; t <= end_ns + 1'000'000; t += 1'000'000) {
      truth.push_back({t, world.ground_truth(static_cast<double>(t) * 1e-9).p_W});
    }
    std::ofstream truth_out(x.truth);
    mmeloc::evaluation::write_tum(truth_out, truth);
    return x;
  }();
  return w;
}

ev::FileRunOptions file_options(const Written& w) {
  ev::FileRunOptions o;
  o.events_file = w.events.string();
  o.radar_uart_file = w.radar.string();
  o.imu_file = w.imu.string();
  o.truth_file = w.truth.string();
  o.radar_offset_s = w.start_s;  // the capture's frame 0 is the span's start on the pad clock
  o.methods = {"mmeloc", "event-mono", "radar-only"};
  o.drone_type = "dji_mini_3_pro";
  return o;
}

int run_tool(const std::string& args, const fs::path& output) {
  return mmeloc::test_support::run_program(MMELOC_EVALUATE_TOOL, args, output);
}
std::string read(const fs::path& p) { return mmeloc::test_support::read_text(p); }

}  // namespace

TEST(EvaluateFilesRoundTrip, GivenSimulatedFilesThenEveryInputReadBackAndMmeLocLocates) {
  const Written& w = written();
  ASSERT_EQ(w.slices, 2000u);
  ASSERT_GT(w.events_n, 0u);
  const ev::RunResult r = ev::run_files(file_options(w));

  // What was written is what the file path played.
  EXPECT_EQ(r.events, w.events_n);
  EXPECT_EQ(r.scans, w.scans);
  EXPECT_EQ(r.radar_points, w.radar_points);
  EXPECT_EQ(r.slices, w.slices);
  EXPECT_EQ(r.imu_samples, w.imu_n);
  EXPECT_NEAR(r.seconds, kSeconds, 1e-9);
  EXPECT_NEAR(r.start_s, w.start_s, 1e-6);
  EXPECT_FALSE(r.cct.available);
  EXPECT_FALSE(r.cct.unavailable_reason.empty());

  const ev::MethodResult* m = r.find("mmeloc");
  ASSERT_NE(m, nullptr);
  EXPECT_GT(r.measurements, 1000u);
  EXPECT_GT(m->scored, 1000u);
  EXPECT_EQ(m->unaligned, 0u);
  EXPECT_LT(m->error.mean, 0.15);
  const ev::MethodResult* mono = r.find("event-mono");
  ASSERT_NE(mono, nullptr);
  EXPECT_GT(mono->scored, 0u);
  const ev::MethodResult* radar = r.find("radar-only");
  ASSERT_NE(radar, nullptr);
  EXPECT_EQ(radar->outputs, w.scans);

  // The simulator path on the same span: the files carry the same data up to the UART's 0.1 dB
  // SNR steps, the TUM file's 1 um and the events' time order within a slice.
  ev::RunOptions ro;
  ro.scenario_file = kScenario;
  ro.seconds = kSeconds;
  ro.in_view_margin_px = kInViewPx;
  ro.methods = {"mmeloc"};
  ro.cct_stats = false;
  const ev::RunResult sim = ev::run(ro);
  EXPECT_DOUBLE_EQ(sim.start_s, w.start_s);
  EXPECT_EQ(r.measurements, sim.measurements);
  const ev::MethodResult* s = sim.find("mmeloc");
  ASSERT_NE(s, nullptr);
  std::printf("mmeloc mean error: files %.4f m (%zu scored), simulator %.4f m (%zu scored)\n",
              m->error.mean, m->scored, s->error.mean, s->scored);
  EXPECT_NEAR(m->error.mean, s->error.mean, 0.05);
}

TEST(EvaluateFilesRoundTrip, GivenTheCommandLineThenTheTableAndTheDocumentedJson) {
  const Written& w = written();
  const fs::path json = w.dir / "files.json", out = w.dir / "files.txt";
  const std::string args = "files --events " + w.events.string() + " --radar-uart " +
                           w.radar.string() + " --imu " + w.imu.string() + " --truth " +
                           w.truth.string() + " --radar-offset-s " + std::to_string(w.start_s) +
                           " --methods mmeloc --seconds 0.5 --json " + json.string();
  ASSERT_EQ(run_tool(args, out), 0) << read(out);
  const std::string text = read(out);
  EXPECT_NE(text.find("files events ("), std::string::npos) << text;
  EXPECT_NE(text.find("CCT recall / precision: not available"), std::string::npos) << text;
  const auto j = nlohmann::json::parse(read(json));
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["source"], "files (mmeloc-evaluate files)");
  const auto& run = j["runs"][0];
  EXPECT_EQ(run["inputs"]["slices"], 500);
  EXPECT_TRUE(run["cct"].is_null());
  EXPECT_TRUE(run.contains("cct_unavailable"));
  EXPECT_EQ(run["files"]["events"], w.events.string());
  EXPECT_GT(run["methods"]["mmeloc"]["count"].get<int>(), 0);
  EXPECT_TRUE(run["methods"]["mmeloc"].contains("latency_p50_ms"));
}

TEST(EvaluateFilesRoundTrip, GivenABadImuLineThenInputErrorNamingFileAndLine) {
  const Written& w = written();
  const fs::path bad = w.dir / "bad_imu.csv", out = w.dir / "bad_imu.txt";
  std::ofstream(bad) << "t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz\n1,0,0,9.8,0,0,0,1,0,0,0\n2,0,0\n";
  const std::string args = "files --events " + w.events.string() + " --radar-uart " +
                           w.radar.string() + " --imu " + bad.string() + " --truth " +
                           w.truth.string();
  EXPECT_EQ(run_tool(args, out), 3);
  const std::string text = read(out);
  EXPECT_NE(text.find(bad.string() + ":3: expected 11 comma-separated fields"), std::string::npos)
      << text;
}

TEST(EvaluateFilesRoundTrip, GivenEventMonoWithoutTheDroneExtentThenAClearError) {
  // Checked before any file is read.
  Written w;
  w.events = "events.raw";
  w.radar = "radar.uart";
  w.truth = "truth.tum";
  ev::FileRunOptions o = file_options(w);
  o.drone_type.clear();
  try {
    ev::run_files(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--drone-extent"), std::string::npos) << e.what();
  }
}

TEST(EvaluateFilesRoundTrip, GivenEventStereoThenRefusedAsFilesHoldOneCamera) {
  Written w;
  w.events = "events.raw";
  w.radar = "radar.uart";
  w.truth = "truth.tum";
  ev::FileRunOptions o = file_options(w);
  o.methods = {"mmeloc", "event-stereo"};
  try {
    ev::run_files(o);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("second camera"), std::string::npos) << e.what();
  }
}

TEST(EvaluateFilesRoundTrip, GivenAllMethodsOnTheCommandLineThenEveryOneButStereo) {
  const Written& w = written();
  const fs::path json = w.dir / "files_all.json", out = w.dir / "files_all.txt";
  const std::string args = "files --events " + w.events.string() + " --radar-uart " +
                           w.radar.string() + " --imu " + w.imu.string() + " --truth " +
                           w.truth.string() + " --radar-offset-s " + std::to_string(w.start_s) +
                           " --drone-type dji_mini_3_pro --methods all --seconds 0.2 --json " +
                           json.string();
  ASSERT_EQ(run_tool(args, out), 0) << read(out);
  const auto methods = nlohmann::json::parse(read(json))["runs"][0]["methods"];
  for (const auto& name : ev::method_names()) {
    EXPECT_EQ(methods.contains(name), name != "event-stereo") << name;
  }
}

TEST(EvaluateFilesRoundTrip, GivenTruthOnAnotherClockThenAnErrorSayingSo) {
  const Written& w = written();
  ev::FileRunOptions o = file_options(w);
  o.methods = {"mmeloc"};
  o.seconds = 0.2;
  o.truth_offset_s = 100.0;
  try {
    ev::run_files(o);
    FAIL() << "no exception";
  } catch (const ev::InputFileError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(w.truth.string()), std::string::npos) << what;
    EXPECT_NE(what.find("no overlap"), std::string::npos) << what;
  }
}
