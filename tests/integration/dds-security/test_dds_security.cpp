// GIVEN the airport's certificates made by deploy/security/make-certs.sh (pads A and B)
// WHEN participants are created with or without them, or with altered permissions
// THEN the pad A radar-driver and tracker exchange radar scans; a participant with no certificate
//      reaches no secure reader; the radar-driver may not publish locations nor pad B's radar;
//      a tampered permissions file and one signed with the participant's own identity key are
//      refused; missing files are named; a secured peer that answers no handshake is reported
//      as a stalled handshake (and only that one: authenticated and refused peers are not), and
//      the service's health turns to error and asks for a restart. (The wire capture is
//      test_dds_wire.cpp.)
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>


#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mmeloc/dds/health_publisher.hpp>
#include <mmeloc/dds/participant.hpp>
#include <mmeloc/dds/partition.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <mmeloc/dds/topics.hpp>
#include <mutex>
#include <sstream>
#include <thread>
#include <vector>

#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/RadarScanPubSubTypes.h"
#include "security_fixture.hpp"

namespace mmeloc::dds {
namespace {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST_F(DdsSecurity, GivenValidIdentitiesThenRadarScansCross) {
  Participant radar(config("A", "radar-driver"));
  Participant tracker(config("A", "tracker"));
  std::atomic<int> received{0};
  auto reader = tracker.make_reader<msg::RadarScanPubSubType>(
      topics::kRadar, profiles::kSensorStream, pad_partition("A"),
      [&](const msg::RadarScan&, const SampleMeta&) { ++received; });
  auto writer = radar.make_writer<msg::RadarScanPubSubType>(topics::kRadar, profiles::kSensorStream,
                                                            pad_partition("A"));
  ASSERT_TRUE(writer.wait_for_matched(1, 20s)) << "secure writer and reader never matched";
  std::this_thread::sleep_for(500ms);  // the reader's side of the match
  for (std::uint64_t k = 0; k < 50 && received.load() < 5; ++k) {
    writer.publish(scan(k));
    std::this_thread::sleep_for(20ms);
  }
  EXPECT_GE(received.load(), 5);
  // Each authenticated the other: no handshake is pending on either side.
  EXPECT_TRUE(radar.stalled_handshakes(0ns).empty());
  EXPECT_TRUE(tracker.stalled_handshakes(0ns).empty());
}

TEST_F(DdsSecurity, GivenNoCertificateThenNoSecureReaderMatchesIt) {
  Participant tracker(config("A", "tracker"));
  std::atomic<int> received{0};
  auto reader = tracker.make_reader<msg::RadarScanPubSubType>(
      topics::kRadar, profiles::kSensorStream, pad_partition("A"),
      [&](const msg::RadarScan&, const SampleMeta&) { ++received; });
  Participant intruder(config("A", "intruder", /*secure=*/false));
  auto writer = intruder.make_writer<msg::RadarScanPubSubType>(
      topics::kRadar, profiles::kSensorStream, pad_partition("A"));
  auto locations = intruder.make_writer<msg::DroneLocationPubSubType>(
      topics::kDroneLocation, profiles::kEstimate, pad_partition("A"));
  EXPECT_FALSE(writer.wait_for_matched(1, 3s));
  for (std::uint64_t k = 0; k < 20; ++k) {
    writer.publish(scan(k));
    locations.publish(msg::DroneLocation{});
    std::this_thread::sleep_for(10ms);
  }
  EXPECT_EQ(received.load(), 0);
  EXPECT_EQ(reader.counters().matched, 0);
  EXPECT_EQ(locations.counters().matched, 0);
  // The intruder failed authentication: refused, which is not a stalled handshake.
  EXPECT_TRUE(tracker.stalled_handshakes(0ns).empty());
}

TEST_F(DdsSecurity, GivenAPeerThatAnswersNoHandshakeThenItsHandshakeIsReportedStalled) {
  Participant tracker(config("A", "tracker"));
  std::atomic<int> calls{0};
  std::vector<StalledHandshake> handed;
  std::mutex handed_mutex;
  HealthPublisher health(tracker,
                         {.service = "tracker",
                          .pad_id = "A",
                          .period = 100ms,
                          .handshake_timeout = 1s,
                          .on_handshake_stalled =
                              [&](const std::vector<StalledHandshake>& s) {
                                std::lock_guard<std::mutex> lock(handed_mutex);
                                handed = s;
                                ++calls;
                              }},
                         pad_partition("A"));
  health.start();
  // The peer: announced, then stopped before any handshake message could be answered.
  const std::string domain = std::to_string(domain_);
  const std::string certs = g_certs.string();
  std::vector<char*> argv{const_cast<char*>(MMELOC_STOPPED_PEER), const_cast<char*>(certs.c_str()),
                          const_cast<char*>("A"), const_cast<char*>("optimizer"),
                          const_cast<char*>(domain.c_str()), nullptr};
  pid_t pid = -1;
  ASSERT_EQ(posix_spawn(&pid, MMELOC_STOPPED_PEER, nullptr, nullptr, argv.data(), environ), 0);
  std::vector<StalledHandshake> stalls;
  for (auto until = std::chrono::steady_clock::now() + 20s;
       stalls.empty() && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(100ms);
    stalls = tracker.stalled_handshakes(1s);
  }
  for (auto until = std::chrono::steady_clock::now() + 5s;
       calls.load() == 0 && std::chrono::steady_clock::now() < until;) {
    std::this_thread::sleep_for(50ms);
  }
  std::this_thread::sleep_for(300ms);  // a second stall report would come by now
  kill(pid, SIGKILL);
  waitpid(pid, nullptr, 0);
  ASSERT_EQ(stalls.size(), 1u) << "the stopped peer's handshake was not reported stalled";
  EXPECT_EQ(stalls[0].peer, "A/optimizer");
  EXPECT_GE(stalls[0].age, 1s);
  EXPECT_EQ(calls.load(), 1);  // once, however long the stall lasts
  std::lock_guard<std::mutex> lock(handed_mutex);
  ASSERT_EQ(handed.size(), 1u);
  EXPECT_EQ(handed[0].peer, "A/optimizer");
}

TEST_F(DdsSecurity, GivenRadarDriverIdentityThenOnlyItsOwnTopicInItsOwnPad) {
  Participant radar(config("A", "radar-driver"));
  // Its own topic in its own pad: allowed.
  EXPECT_EQ(error_of([&] {
              auto w = radar.make_writer<msg::RadarScanPubSubType>(
                  topics::kRadar, profiles::kSensorStream, pad_partition("A"));
            }),
            "");
  // The location topic: refused by its permissions.
  EXPECT_NE(error_of([&] {
              auto w = radar.make_writer<msg::DroneLocationPubSubType>(
                  topics::kDroneLocation, profiles::kEstimate, pad_partition("A"));
            }),
            "");
  // Pad B's radar topic: refused (its grant is for partition pad.A).
  EXPECT_NE(error_of([&] {
              auto w = radar.make_writer<msg::RadarScanPubSubType>(
                  topics::kRadar, profiles::kSensorStream, pad_partition("B"));
            }),
            "");
}

TEST_F(DdsSecurity, GivenTamperedPermissionsThenParticipantRefused) {
  const fs::path dir = copy_of_certs("tampered");
  ParticipantConfig c = config("A", "radar-driver");
  c.security = SecurityFiles::in_directory(dir, "A", "radar-driver");
  EXPECT_EQ(error_of([&] { Participant p(c); }), "");  // control: the copy as made works
  // Grant the radar-driver drone_location in the signed text: the signature no longer verifies.
  std::string p7s = read_file(dir / "permissions_A_radar-driver.p7s");
  const auto at = p7s.find("<topic>mmeloc/radar</topic>");
  ASSERT_NE(at, std::string::npos);
  p7s.replace(at, std::string("<topic>mmeloc/radar</topic>").size(),
              "<topic>mmeloc/drone_location</topic>");
  std::ofstream(dir / "permissions_A_radar-driver.p7s", std::ios::binary) << p7s;
  EXPECT_NE(error_of([&] { Participant p(c); }), "");
}

TEST_F(DdsSecurity, GivenPermissionsSignedWithOwnIdentityKeyThenRefused) {
  const fs::path dir = copy_of_certs("self-signed");
  ParticipantConfig c = config("A", "radar-driver");
  c.security = SecurityFiles::in_directory(dir, "A", "radar-driver");
  EXPECT_EQ(error_of([&] { Participant p(c); }), "");  // control: the copy as made works
  // The radar-driver grants itself drone_location and signs it with its own identity key.
  const std::string xml = (dir / "permissions_A_radar-driver.xml").string();
  const std::string cmd =
      "sed -i 's|<topic>mmeloc/radar</topic>|<topic>mmeloc/drone_location</topic>|' " + xml +
      " && openssl smime -sign -in " + xml + " -text -out " +
      (dir / "permissions_A_radar-driver.p7s").string() + " -signer " +
      (dir / "identity_A_radar-driver.pem").string() + " -inkey " +
      (dir / "identity_A_radar-driver.key").string();
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  // Either the participant is refused, or (if it starts) it gets no location writer.
  bool refused = false;
  try {
    Participant p(c);
    refused = !error_of([&] {
                 auto w = p.make_writer<msg::DroneLocationPubSubType>(
                     topics::kDroneLocation, profiles::kEstimate, pad_partition("A"));
               }).empty();
  } catch (const std::exception&) {
    refused = true;
  }
  EXPECT_TRUE(refused);
}

TEST_F(DdsSecurity, GivenMissingCertificateThenErrorNamesIt) {
  ParticipantConfig c = config("A", "radar-driver");
  c.security->private_key = g_certs / "no-such.key";
  const std::string e = error_of([&] { Participant p(c); });
  EXPECT_NE(e.find("private key"), std::string::npos) << e;
  EXPECT_NE(e.find("no-such.key"), std::string::npos) << e;
  EXPECT_NE(e.find("make-certs.sh"), std::string::npos) << e;
}

}  // namespace
}  // namespace mmeloc::dds
