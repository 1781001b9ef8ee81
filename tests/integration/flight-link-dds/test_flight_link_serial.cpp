// mmeloc-flight-link on a serial port: a pseudo-terminal stands in for the FC's telemetry port.
// The test writes the FC's frames (with garbage between them) to the master side and reads the
// node's frames from it.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <random>
#include <regex>
#include <sstream>

#include "child_process.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/flight_link/mavlink.hpp"
#include "mmeloc/flight_link/messages.hpp"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"

namespace mdds = mmeloc::dds;
namespace msg = mmeloc::msg;
namespace fl = mmeloc::flight_link;
using mmeloc::dds::test::ChildProcess;
using namespace std::chrono_literals;

TEST(FlightLinkSerial, ImuInAndHeartbeatOutOverAPseudoTerminal) {
  int master = -1, slave = -1;
  char name[256] = {};
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  termios raw{};
  ::tcgetattr(slave, &raw);
  ::cfmakeraw(&raw);
  ::tcsetattr(slave, TCSANOW, &raw);

  const int domain = 20 + static_cast<int>((getpid() + 101) % 200);
  const auto dir =
      std::filesystem::temp_directory_path() / ("flight_link_serial_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string pad_file = (dir / "pad.yaml").string();
  std::ofstream(pad_file) << "version: 1\ndds:\n  domain_id: 0\n  pad_id: A\n"
                             "  qos_file: config/qos/mmeloc_qos.xml\n"
                             "  participant_profile: mmeloc_participant_local\n";
  // The shipped serial configuration with the pseudo-terminal as device and the sim's clock.
  std::ifstream shipped("config/flight-link/flight_link_serial.yaml");
  std::stringstream text;
  text << shipped.rdbuf();
  std::string cfg = std::regex_replace(text.str(), std::regex("device: /dev/ttyUSB0"),
                                       std::string("device: ") + name);
  cfg = std::regex_replace(cfg, std::regex("clock: host_monotonic"), "clock: fc_boot");
  const std::string cfg_file = (dir / "flight_link.yaml").string();
  std::ofstream(cfg_file) << cfg;

  mdds::Participant participant({.profile = std::string(mdds::profiles::kParticipantLocal),
                                 .domain_id = domain,
                                 .name = "flight-link-serial-test"});
  std::mutex mutex;
  std::vector<msg::ImuSample> got;
  auto imu_reader = participant.make_reader<msg::ImuSamplePubSubType>(
      mdds::topics::kImu, mdds::profiles::kSensorStream, "pad.A",
      [&](const msg::ImuSample& s, const mdds::SampleMeta&) {
        if (s.header().stamp_ns() == 1000) return;  // a priming sample (below)
        std::lock_guard<std::mutex> lock(mutex);
        got.push_back(s);
      });

  ChildProcess node({MMELOC_FLIGHT_LINK, "--config", cfg_file, "--pad-config", pad_file, "--domain",
                     std::to_string(domain)});
  ASSERT_TRUE(imu_reader.wait_for_matched(1, 20s));

  // The node's IMU writer must have matched our reader too before samples count (best effort):
  // prime the path until one sample arrives.
  fl::Encoder fc(1, 1);
  bool primed = false;
  for (int i = 0; i < 200 && !primed; ++i) {
    std::vector<std::uint8_t> prime;
    fl::HighresImu m;
    m.time_usec = 1;
    m.fields_updated = fl::kHighresImuAccelGyro;
    fl::encode(fc, m, prime);
    ASSERT_EQ(::write(master, prime.data(), prime.size()), static_cast<ssize_t>(prime.size()));
    primed = imu_reader.wait_for_received(1, 100ms);
  }
  ASSERT_TRUE(primed) << "no IMU sample from the serial line";

  // GIVEN the FC's frames with random garbage between them, written in odd-sized pieces
  std::vector<std::uint8_t> stream;
  std::mt19937 rng(3);
  fl::Heartbeat hb;
  hb.type = fl::kMavTypeQuadrotor;
  hb.autopilot = fl::kMavAutopilotPx4;
  fl::encode(fc, hb, stream);
  constexpr int kImu = 50;
  for (int i = 0; i < kImu; ++i) {
    for (int g = 0; g < 300; ++g) stream.push_back(static_cast<std::uint8_t>(rng()));
    fl::HighresImu m;
    m.time_usec = 1'000'000 + static_cast<std::uint64_t>(i) * 2500;
    m.xacc = 0.5f;
    m.zacc = -9.75f;
    m.zgyro = 0.25f;
    m.fields_updated = fl::kHighresImuAccelGyro;
    fl::encode(fc, m, stream);
  }
  std::size_t pos = 0, chunk = 1;
  while (pos < stream.size()) {
    const std::size_t n = std::min(chunk, stream.size() - pos);
    ASSERT_EQ(::write(master, stream.data() + pos, n), static_cast<ssize_t>(n));
    pos += n;
    chunk = chunk * 5 % 997 + 1;
  }

  // THEN every IMU frame comes out on DDS in frame D (FRD -> FLU), despite the garbage
  const auto until = std::chrono::steady_clock::now() + 20s;
  auto count = [&] {
    std::lock_guard<std::mutex> lock(mutex);
    return got.size();
  };
  while (count() < static_cast<std::size_t>(kImu) && std::chrono::steady_clock::now() < until) {
    imu_reader.wait_for_received(imu_reader.counters().received + 1, 1s);
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    ASSERT_EQ(got.size(), static_cast<std::size_t>(kImu));
    for (int i = 0; i < kImu; ++i) {
      EXPECT_EQ(got[i].header().stamp_ns(), (1'000'000 + i * 2500) * 1000ll);
      EXPECT_EQ(got[i].linear_acceleration()[0], 0.5);
      EXPECT_EQ(got[i].linear_acceleration()[2], double(9.75f));
      EXPECT_EQ(got[i].angular_velocity()[2], -0.25);
    }
  }

  // AND the node's HEARTBEAT (onboard controller, component 191) arrives on the line
  fl::Parser parser(fl::find_message);
  bool heartbeat = false;
  const auto deadline = std::chrono::steady_clock::now() + 10s;
  while (!heartbeat && std::chrono::steady_clock::now() < deadline) {
    pollfd pfd{master, POLLIN, 0};
    if (::poll(&pfd, 1, 500) <= 0) continue;
    std::uint8_t buf[512];
    const ssize_t n = ::read(master, buf, sizeof buf);
    if (n <= 0) continue;
    parser.feed(std::span<const std::uint8_t>(buf, static_cast<std::size_t>(n)),
                [&](const fl::Frame& f) {
                  fl::Heartbeat h;
                  if (fl::decode(f, h) && f.compid == 191 && h.type == 18) heartbeat = true;
                });
  }
  EXPECT_TRUE(heartbeat);
  EXPECT_EQ(node.terminate(10s), 0);
  ::close(slave);
  ::close(master);
  std::filesystem::remove_all(dir);
}
