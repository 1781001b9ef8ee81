// GIVEN the discovery and authentication events of a secured participant's peers, in the orders
//       the library may report them
// WHEN  a peer stays discovered without completing its handshake
// THEN  it is reported as stalled once, and only after the timeout; an authenticated or refused
//       peer never is, a removed one is forgotten, and a monitor's stall does not restart a service.
#include <gtest/gtest.h>

#include <mmeloc/dds/handshake_watch.hpp>

namespace mmeloc::dds {
namespace {

using namespace std::chrono_literals;
using Clock = HandshakeWatch::Clock;

TEST(HandshakeWatch, GivenAPeerNeverAuthorizedThenStalledOnlyAfterTheTimeout) {
  HandshakeWatch w;
  const Clock::time_point t0{};
  w.discovered("g1", "A/optimizer", t0);
  EXPECT_TRUE(w.stalled(t0 + 9999ms, 10s).empty());
  const auto s = w.stalled(t0 + 12s, 10s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].peer, "A/optimizer");
  EXPECT_EQ(s[0].guid, "g1");
  EXPECT_EQ(s[0].age, 12s);
}

TEST(HandshakeWatch, GivenAuthorizedThenNotStalledAndTheHandshakeTimeIsMeasured) {
  HandshakeWatch w;
  const Clock::time_point t0{};
  w.discovered("g1", "A/tracker", t0);
  const auto done = w.authorized("g1", t0 + 250ms);
  EXPECT_EQ(done.took, 250ms);
  EXPECT_EQ(done.peer, "A/tracker");
  EXPECT_TRUE(w.stalled(t0 + 1h, 10s).empty());
  EXPECT_EQ(w.authorized_count(), 1u);
}

TEST(HandshakeWatch, GivenAuthorizationReportedBeforeDiscoveryThenNotStalled) {
  HandshakeWatch w;
  const Clock::time_point t0{};
  const auto done = w.authorized("g1", t0);  // its discovery not seen yet: nothing to measure
  EXPECT_EQ(done.took, 0ns);
  EXPECT_EQ(done.peer, "g1");
  w.discovered("g1", "A/tracker", t0 + 1ms);
  EXPECT_TRUE(w.stalled(t0 + 1h, 10s).empty());
}

TEST(HandshakeWatch, GivenAPeerWithoutCertificatesThenRefusedNotStalled) {
  HandshakeWatch w;
  const Clock::time_point t0{};
  w.discovered("g1", "", t0);
  w.refused("g1", t0 + 5ms);
  w.refused("g2", t0 + 5ms);  // refused before its discovery was reported
  w.discovered("g2", "", t0 + 6ms);
  EXPECT_TRUE(w.stalled(t0 + 1h, 10s).empty());
  EXPECT_EQ(w.refused_count(), 2u);
  EXPECT_EQ(w.authorized_count(), 0u);
}

TEST(HandshakeWatch, GivenARemovedPeerThenForgottenAndARediscoveryStartsAnew) {
  HandshakeWatch w;
  const Clock::time_point t0{};
  w.discovered("g1", "A/tracker", t0);
  w.authorized("g1", t0 + 10ms);
  w.removed("g1");
  w.discovered("g1", "A/tracker", t0 + 20s);  // back (restarted with the same GUID prefix)
  EXPECT_TRUE(w.stalled(t0 + 29s, 10s).empty());
  const auto s = w.stalled(t0 + 31s, 10s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].age, 11s);
  w.removed("g1");
  EXPECT_TRUE(w.stalled(t0 + 1h, 10s).empty());
}

TEST(HandshakeWatch, GivenANamelessPeerThenItsGuidNamesIt) {
  HandshakeWatch w;
  w.discovered("01.0f.aa", "", Clock::time_point{});
  const auto s = w.stalled(Clock::time_point{} + 10s, 10s);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].peer, "01.0f.aa");
}

TEST(HandshakeWatch, GivenAMonitorThenItsStallDoesNotRestartAService) {
  EXPECT_FALSE(stall_warrants_restart({.peer = "airport/monitor", .guid = "g", .age = 20s}));
  EXPECT_TRUE(stall_warrants_restart({.peer = "airport/recorder", .guid = "g", .age = 20s}));
  EXPECT_TRUE(stall_warrants_restart({.peer = "A/tracker", .guid = "g", .age = 20s}));
}

}  // namespace
}  // namespace mmeloc::dds
