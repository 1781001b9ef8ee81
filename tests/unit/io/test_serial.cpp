// GIVEN a pseudo-terminal standing in for a UART WHEN opened as a raw serial line THEN it is 8N1,
// raw, at the asked rate, and bytes cross unchanged; rates termios lacks and missing devices are
// errors naming them.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <pty.h>
#include <termios.h>
#include <unistd.h>

#include <stdexcept>
#include <system_error>

#include "mmeloc/io/serial.hpp"

using mmeloc::io::is_supported_baud;
using mmeloc::io::open_raw_serial;

TEST(Serial, GivenCommonRatesThenSupported) {
  EXPECT_TRUE(is_supported_baud(115200));  // IWR1843 CLI port, MAVLink telemetry
  EXPECT_TRUE(is_supported_baud(921600));  // IWR1843 data port
  EXPECT_FALSE(is_supported_baud(100000));
  EXPECT_FALSE(is_supported_baud(0));
}

TEST(Serial, GivenPtyThenRaw8N1AtTheRateAndBytesCross) {
  int master = -1, slave = -1;
  char name[256];
  ASSERT_EQ(::openpty(&master, &slave, name, nullptr, nullptr), 0);
  const int fd = open_raw_serial(name, 115200);
  termios tio{};
  ASSERT_EQ(::tcgetattr(fd, &tio), 0);
  EXPECT_EQ(::cfgetospeed(&tio), static_cast<speed_t>(B115200));
  EXPECT_EQ(tio.c_cflag & CSIZE, static_cast<tcflag_t>(CS8));
  EXPECT_EQ(tio.c_cflag & (PARENB | CSTOPB | CRTSCTS), 0u);
  EXPECT_EQ(tio.c_lflag & (ICANON | ECHO), 0u);  // raw: no line editing, no echo
  const unsigned char out[] = {0xFD, 0x00, '\n', '\r', 0x11};  // bytes a cooked tty would alter
  ASSERT_EQ(::write(master, out, sizeof out), static_cast<ssize_t>(sizeof out));
  unsigned char in[8] = {};
  ssize_t got = 0;
  for (int tries = 0; tries < 100 && got < static_cast<ssize_t>(sizeof out); ++tries) {
    const ssize_t n = ::read(fd, in + got, sizeof in - static_cast<std::size_t>(got));
    if (n > 0) got += n;
    if (n <= 0) ::usleep(1000);
  }
  ASSERT_EQ(got, static_cast<ssize_t>(sizeof out));
  for (std::size_t i = 0; i < sizeof out; ++i) EXPECT_EQ(in[i], out[i]) << i;
  ::close(fd);
  ::close(slave);
  ::close(master);
}

TEST(Serial, GivenUnsupportedRateThenInvalidArgumentNamingIt) {
  try {
    open_raw_serial("/dev/null", 100000);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("100000"), std::string::npos) << e.what();
  }
}

TEST(Serial, GivenMissingDeviceThenSystemErrorNamingIt) {
  try {
    open_raw_serial("/dev/mmeloc-no-such-tty", 115200);
    FAIL() << "expected system_error";
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("/dev/mmeloc-no-such-tty"), std::string::npos) << e.what();
    EXPECT_EQ(e.code().value(), ENOENT);
  }
}
