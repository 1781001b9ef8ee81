#include "mmeloc/io/serial.hpp"

#include <fcntl.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace mmeloc::io {

namespace {

constexpr std::array<std::pair<int, speed_t>, 17> kRates{{
    {1200, B1200},       {2400, B2400},       {4800, B4800},       {9600, B9600},
    {19200, B19200},     {38400, B38400},     {57600, B57600},     {115200, B115200},
    {230400, B230400},   {460800, B460800},   {500000, B500000},   {576000, B576000},
    {921600, B921600},   {1000000, B1000000}, {1500000, B1500000}, {2000000, B2000000},
    {3000000, B3000000},
}};

constexpr std::array<int, kRates.size()> kBauds = [] {
  std::array<int, kRates.size()> b{};
  for (std::size_t i = 0; i < kRates.size(); ++i) b[i] = kRates[i].first;
  return b;
}();

[[noreturn]] void fail(int fd, const std::string& what, const std::string& device) {
  const int e = errno;
  if (fd >= 0) ::close(fd);
  throw std::system_error(e, std::generic_category(), what + " " + device);
}

}  // namespace

std::span<const int> supported_bauds() { return kBauds; }

bool is_supported_baud(int baud) {
  return std::find(kBauds.begin(), kBauds.end(), baud) != kBauds.end();
}

int open_raw_serial(const std::string& device, int baud, bool nonblocking) {
  const auto rate = std::find_if(kRates.begin(), kRates.end(),
                                 [baud](const auto& r) { return r.first == baud; });
  if (rate == kRates.end()) {
    throw std::invalid_argument("unsupported baud rate " + std::to_string(baud) + " for " +
                                device + " (termios offers 1200 ... 3000000)");
  }
  const int fd = ::open(device.c_str(), O_RDWR | O_NOCTTY | O_CLOEXEC | (nonblocking ? O_NONBLOCK : 0));
  if (fd < 0) fail(-1, "cannot open", device);
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) fail(fd, "tcgetattr", device);
  ::cfmakeraw(&tio);  // no echo, no line editing, no CR/LF translation, 8 data bits
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CSTOPB | PARENB | CRTSCTS);
  tio.c_iflag &= ~static_cast<tcflag_t>(IXON | IXOFF | IXANY);
  tio.c_cc[VMIN] = 0;  // read() returns what is there; waiting is done by poll()
  tio.c_cc[VTIME] = 0;
  if (::cfsetispeed(&tio, rate->second) != 0 || ::cfsetospeed(&tio, rate->second) != 0 ||
      ::tcsetattr(fd, TCSANOW, &tio) != 0) {
    fail(fd, "cannot configure", device);
  }
  ::tcflush(fd, TCIOFLUSH);
  return fd;
}

}  // namespace mmeloc::io
