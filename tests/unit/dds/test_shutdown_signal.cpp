#include <gtest/gtest.h>
#include <pthread.h>

#include <chrono>
#include <csignal>
#include <cstdlib>
#include <mmeloc/app/main.hpp>
#include <mmeloc/dds/health_publisher.hpp>
#include <mmeloc/dds/shutdown_signal.hpp>
#include <sstream>
#include <string>
#include <vector>
#include <thread>

namespace mmeloc::dds {
namespace {

using namespace std::chrono_literals;

bool blocked_in_this_thread(int signal) {
  sigset_t mask;
  pthread_sigmask(SIG_BLOCK, nullptr, &mask);
  return sigismember(&mask, signal) == 1;
}

TEST(ShutdownSignal, ASigtermWakesTheWaiter) {
  // GIVEN a shutdown signal
  ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.requested());
  // WHEN the process receives SIGTERM
  ASSERT_EQ(kill(getpid(), SIGTERM), 0);
  // THEN wait_for returns early with the request and the signal
  EXPECT_TRUE(shutdown.wait_for(10s));
  EXPECT_TRUE(shutdown.requested());
  EXPECT_EQ(shutdown.signal_number(), SIGTERM);
}

TEST(ShutdownSignal, ASigintWakesTheWaiter) {
  ShutdownSignal shutdown;
  ASSERT_EQ(kill(getpid(), SIGINT), 0);
  shutdown.wait();
  EXPECT_EQ(shutdown.signal_number(), SIGINT);
}

TEST(ShutdownSignal, RequestFromAnotherThreadWakesTheWaiter) {
  ShutdownSignal shutdown;
  std::thread worker([&] { shutdown.request(); });
  EXPECT_TRUE(shutdown.wait_for(10s));
  worker.join();
  EXPECT_EQ(shutdown.signal_number(), 0);
}

TEST(ShutdownSignal, RestartRequestWakesTheWaiterAndIsRemembered) {
  ShutdownSignal shutdown;
  EXPECT_FALSE(shutdown.restart_requested());
  std::thread worker([&] { shutdown.request_restart(); });
  EXPECT_TRUE(shutdown.wait_for(10s));
  worker.join();
  EXPECT_TRUE(shutdown.requested());
  EXPECT_TRUE(shutdown.restart_requested());
  EXPECT_EQ(shutdown.signal_number(), 0);
}

TEST(ShutdownSignal, PlainRequestIsNotARestart) {
  ShutdownSignal shutdown;
  shutdown.request();
  EXPECT_TRUE(shutdown.requested());
  EXPECT_FALSE(shutdown.restart_requested());
  shutdown.request_restart();  // too late: a stop was asked for first
  EXPECT_FALSE(shutdown.restart_requested());
}

TEST(ShutdownSignal, StalledHandshakeHandlerRestartsItselfThenAsksForThePeerThenOnlyReports) {
  const std::vector<StalledHandshake> stall{{.peer = "A/tracker", .guid = "g", .age = 12s},
                                            {.peer = "01.0f.aa", .guid = "01.0f.aa", .age = 12s}};
  const auto run = [&](const char* start, std::string& out) {
    setenv(app::kStartNumberVariable, start, 1);
    ShutdownSignal shutdown;
    ::testing::internal::CaptureStdout();
    restart_on_stalled_handshake(shutdown)(stall);
    // Only the requests for mmeloc-launch (the log shares stdout).
    std::istringstream lines(::testing::internal::GetCapturedStdout());
    out.clear();
    for (std::string line; std::getline(lines, line);) {
      if (line.rfind(app::kRestartPeerLine, 0) == 0) out += line + "\n";
    }
    return shutdown.restart_requested();
  };
  std::string out;
  EXPECT_TRUE(run("1", out)) << "first start: this side restarts";
  EXPECT_EQ(out, "");
  EXPECT_FALSE(run("2", out)) << "second start: the peer is asked for instead";
  EXPECT_EQ(out, std::string(app::kRestartPeerLine) + "A/tracker\n") << "named peers only";
  EXPECT_FALSE(run("3", out)) << "third start: only reported";
  EXPECT_EQ(out, "");
  unsetenv(app::kStartNumberVariable);
}

TEST(ShutdownSignal, WaitForTimesOutWithoutARequest) {
  ShutdownSignal shutdown;
  const auto begin = std::chrono::steady_clock::now();
  EXPECT_FALSE(shutdown.wait_for(20ms));
  EXPECT_GE(std::chrono::steady_clock::now() - begin, 20ms);
  EXPECT_FALSE(shutdown.requested());
}

TEST(ShutdownSignal, BlocksTheSignalsWhileAliveAndRestoresTheMask) {
  ASSERT_FALSE(blocked_in_this_thread(SIGTERM));
  {
    ShutdownSignal shutdown;
    EXPECT_TRUE(blocked_in_this_thread(SIGTERM));
    EXPECT_TRUE(blocked_in_this_thread(SIGINT));
  }
  EXPECT_FALSE(blocked_in_this_thread(SIGTERM));
  EXPECT_FALSE(blocked_in_this_thread(SIGINT));
}

}  // namespace
}  // namespace mmeloc::dds
