#include <gtest/gtest.h>
#include <pthread.h>

#include <chrono>
#include <csignal>
#include <mmeloc/dds/shutdown_signal.hpp>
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
