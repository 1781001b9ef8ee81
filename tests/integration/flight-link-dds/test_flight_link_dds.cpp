// mmeloc-flight-link as a process on DDS, against mmeloc-flight-link-sim-fc on the default
// scenario over UDP on loopback. Judged by the samples and health seen on DDS and by the
// simulated FC's exit code (it checks every LANDING_TARGET against the true pad position).
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <thread>

#include "child_process.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/msg/ServiceHealthPubSubTypes.h"
#include "mmeloc/scenario/imu.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/world.hpp"

namespace mdds = mmeloc::dds;
namespace msg = mmeloc::msg;
using mmeloc::dds::test::ChildProcess;
using namespace std::chrono_literals;

namespace {

constexpr const char* kScenario = "config/scenarios/indoor_default.yaml";

class FlightLinkDds : public ::testing::Test {
 protected:
  void SetUp() override {
    const int salt = static_cast<int>(getpid() % 200);
    domain_ = 20 + salt;
    node_port_ = 30000 + 2 * (getpid() % 10000);
    fc_port_ = node_port_ + 1;
    dir_ = std::filesystem::temp_directory_path() / ("flight_link_dds_" + std::to_string(getpid()));
    std::filesystem::create_directories(dir_);
    pad_file_ = (dir_ / "pad.yaml").string();
    std::ofstream(pad_file_) << "version: 1\n"
                                "dds:\n"
                                "  domain_id: 0\n"
                                "  pad_id: A\n"
                                "  qos_file: config/qos/mmeloc_qos.xml\n"
                                "  participant_profile: mmeloc_participant_local\n";
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::vector<std::string> node_argv() const {
    return {MMELOC_FLIGHT_LINK,
            "--config",
            "config/flight-link/flight_link_sim.yaml",
            "--pad-config",
            pad_file_,
            "--domain",
            std::to_string(domain_),
            "--bind-port",
            std::to_string(node_port_),
            "--remote-port",
            std::to_string(fc_port_)};
  }
  std::vector<std::string> fc_argv(double duration_s, int expect_landing_targets) const {
    return {MMELOC_FLIGHT_LINK_SIM_FC, "--scenario", kScenario, "--duration",
            std::to_string(duration_s), "--bind-port", std::to_string(fc_port_), "--remote-port",
            std::to_string(node_port_), "--expect-heartbeats", "2", "--expect-landing-targets",
            std::to_string(expect_landing_targets),
            // The pad is (-1, -2, 0) m in the FC's local frame (sim_fc.yaml's origin): a fix
            // equal to the ground truth must give it to within interpolation and float error.
            "--max-pad-error-m", "0.02"};
  }

  int domain_ = 0;
  int node_port_ = 0, fc_port_ = 0;
  std::filesystem::path dir_;
  std::string pad_file_;
};

}  // namespace

TEST_F(FlightLinkDds, ScenarioImuOutLandingTargetsInAndLinkLossInHealth) {
  // GIVEN the scenario's world model (the same the simulated FC flies)
  const mmeloc::scenario::ScenarioConfig scenario = mmeloc::scenario::load_scenario(kScenario);
  const mmeloc::scenario::World world(scenario, scenario.seed);
  mdds::Participant participant({.profile = std::string(mdds::profiles::kParticipantLocal),
                                 .domain_id = domain_,
                                 .name = "flight-link-test"});
  // Callback readers only: a take-mode reader of a fast best-effort topic can deadlock against
  // its own listener in common/dds (see the report).
  std::mutex imu_mutex;
  std::vector<msg::ImuSample> imu_samples;
  std::atomic<std::int64_t> last_stamp{0};
  auto imu_reader = participant.make_reader<msg::ImuSamplePubSubType>(
      mdds::topics::kImu, mdds::profiles::kSensorStream, "pad.A",
      [&](const msg::ImuSample& in, const mdds::SampleMeta&) {
        std::int64_t prev = last_stamp.load();
        while (in.header().stamp_ns() > prev &&
               !last_stamp.compare_exchange_weak(prev, in.header().stamp_ns())) {
        }
        std::lock_guard<std::mutex> lock(imu_mutex);
        if (imu_samples.size() < 200) imu_samples.push_back(in);
      });
  auto location_writer = participant.make_writer<msg::DroneLocationPubSubType>(
      mdds::topics::kDroneLocation, mdds::profiles::kEstimate, "pad.A");
  std::mutex health_mutex;
  std::vector<msg::ServiceHealth> reports;
  auto health_reader = participant.make_reader<msg::ServiceHealthPubSubType>(
      mdds::topics::kHealth, mdds::profiles::kHealth, "pad.A",
      [&](const msg::ServiceHealth& h, const mdds::SampleMeta&) {
        std::lock_guard<std::mutex> lock(health_mutex);
        reports.push_back(h);
      });

  // WHEN the node and the simulated FC run
  ChildProcess node(node_argv());
  ASSERT_TRUE(imu_reader.wait_for_matched(1, 20s)) << "flight-link's IMU writer not discovered";
  ASSERT_TRUE(location_writer.wait_for_matched(1, 20s));
  constexpr int kFixes = 100;
  ChildProcess fc(fc_argv(10.0, kFixes));

  // THEN the scenario's IMU comes out on DDS in frame D, equal to the scenario's IMU simulator
  mmeloc::scenario::ImuSimulator imu_sim(world);
  const double rate = imu_sim.config().rate_hz;
  std::vector<mmeloc::scenario::ImuSample> truth;
  ASSERT_TRUE(imu_reader.wait_for_received(200, 30s)) << "IMU samples on DDS";
  std::vector<msg::ImuSample> samples;
  {
    std::lock_guard<std::mutex> lock(imu_mutex);
    samples = imu_samples;
  }
  ASSERT_EQ(samples.size(), 200u);
  for (const msg::ImuSample& s : samples) {
    EXPECT_EQ(s.header().frame_id(), "D");
    EXPECT_EQ(s.header().pad_id(), "A");
    const auto k = static_cast<std::size_t>(std::llround(s.header().stamp_ns() * 1e-9 * rate));
    while (truth.size() <= k) truth.push_back(imu_sim.next());
    const auto& t = truth[k];
    // Specific force and rate travel as float32 in HIGHRES_IMU.
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(s.linear_acceleration()[i], t.accel_D[i], 1e-5 * (1 + std::abs(t.accel_D[i])));
      EXPECT_NEAR(s.angular_velocity()[i], t.gyro_D[i], 1e-6 * (1 + std::abs(t.gyro_D[i])));
    }
    EXPECT_EQ(s.header().stamp_ns() / 1000, t.stamp_ns / 1000);  // microsecond resolution
    ASSERT_TRUE(s.orientation_valid());
    const Eigen::Quaterniond q(s.orientation()[0], s.orientation()[1], s.orientation()[2],
                               s.orientation()[3]);
    // ATTITUDE is at 100 Hz: at most 10 ms older than the IMU sample.
    EXPECT_LT(q.angularDistance(world.drone_at_ns(s.header().stamp_ns()).q_WD), 0.02);
  }

  // AND fixes (the ground truth as DroneLocation, 50 Hz, at the latest IMU time) reach the FC
  // as LANDING_TARGETs with the pad's position in its local frame (judged by its exit code)
  msg::DroneLocation loc;
  loc.header().pad_id("A");
  loc.header().frame_id("W");
  loc.status(msg::LOCATION_TRACKING);
  for (int i = 0; i < kFixes + 20; ++i) {
    const std::int64_t stamp = last_stamp.load();
    const auto d = world.drone_at_ns(stamp);
    loc.header().stamp_ns(stamp);
    loc.header().seq(static_cast<std::uint64_t>(i));
    for (int j = 0; j < 3; ++j) loc.p_W()[j] = d.p_W[j];
    loc.covariance_W().fill(0.0);
    loc.covariance_W()[0] = loc.covariance_W()[4] = loc.covariance_W()[8] = 1e-4;
    ASSERT_TRUE(location_writer.publish(loc));
    std::this_thread::sleep_for(20ms);  // the fix rate of the test's stand-in optimizer
  }
  // A LOST estimate is never sent (the FC would reject nothing, but must not steer by it).
  loc.status(msg::LOCATION_LOST);
  location_writer.publish(loc);

  const auto fc_exit = fc.wait_for_exit(30s);
  ASSERT_TRUE(fc_exit.has_value()) << "simulated FC did not finish";
  EXPECT_EQ(*fc_exit, 0) << "the simulated FC's checks failed (landing targets, pad error, "
                            "heartbeats): see its summary line above";

  // AND once the FC is silent the node reports the link lost in its health (3 s timeout)
  bool lost = false;
  for (int tries = 0; tries < 100 && !lost; ++tries) {
    std::size_t seen = 0;
    {
      std::lock_guard<std::mutex> lock(health_mutex);
      seen = reports.size();
    }
    health_reader.wait_for_received(seen + 1, 200ms);
    std::lock_guard<std::mutex> lock(health_mutex);
    for (const auto& h : reports) {
      if (h.level() != msg::HEALTH_ERROR) continue;
      for (const auto& c : h.counters()) {
        if (c.name() == "link_losses" && c.value() >= 1) lost = true;
      }
    }
  }
  EXPECT_TRUE(lost) << "no health report with HEALTH_ERROR and link_losses >= 1";
  {
    std::lock_guard<std::mutex> lock(health_mutex);
    std::uint64_t landing_targets = 0, unusable = 0;
    for (const auto& h : reports) {
      for (const auto& c : h.counters()) {
        if (c.name() == "landing_targets_out")
          landing_targets = std::max(landing_targets, c.value());
        if (c.name() == "fixes_unusable") unusable = std::max(unusable, c.value());
      }
    }
    EXPECT_GE(landing_targets, static_cast<std::uint64_t>(kFixes));
    EXPECT_EQ(unusable, 1u);
  }
  EXPECT_EQ(node.terminate(10s), 0);
}
