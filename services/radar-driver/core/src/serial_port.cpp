#include "mmeloc/radar_driver/serial_port.hpp"

#include "mmeloc/io/serial.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>  // tcflush
#include <unistd.h>

#include <cerrno>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace mmeloc::radar_driver {

namespace {

constexpr std::size_t kMaxLine = 4096;  // [byte] longest line returned in one piece

[[noreturn]] void fail(const std::string& what, const std::string& device) {
  throw std::system_error(errno, std::generic_category(), what + " " + device);
}

// Waits up to `timeout` for fd to become readable; false on timeout. EINTR restarts the wait with
// the full timeout, which only lengthens it.
bool wait_readable(int fd, std::chrono::milliseconds timeout, const std::string& device) {
  pollfd p{fd, POLLIN, 0};
  for (;;) {
    const int r = ::poll(&p, 1, static_cast<int>(timeout.count()));
    if (r > 0) return true;
    if (r == 0) return false;
    if (errno != EINTR) fail("poll", device);
  }
}

}  // namespace

SerialPort::SerialPort(const std::string& device, int baud)
    : device_(device), fd_(io::open_raw_serial(device, baud)) {}

SerialPort::~SerialPort() { close_fd(); }

SerialPort::SerialPort(SerialPort&& other) noexcept
    : device_(std::move(other.device_)),
      fd_(std::exchange(other.fd_, -1)),
      pending_(std::move(other.pending_)) {}

SerialPort& SerialPort::operator=(SerialPort&& other) noexcept {
  if (this != &other) {
    close_fd();
    device_ = std::move(other.device_);
    fd_ = std::exchange(other.fd_, -1);
    pending_ = std::move(other.pending_);
  }
  return *this;
}

void SerialPort::close_fd() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

std::size_t SerialPort::read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout) {
  if (out.empty() || !wait_readable(fd_, timeout, device_)) return 0;
  for (;;) {
    const ssize_t n = ::read(fd_, out.data(), out.size());
    if (n >= 0) return static_cast<std::size_t>(n);
    if (errno != EINTR && errno != EAGAIN) fail("read", device_);
    if (errno == EAGAIN) return 0;
  }
}

void SerialPort::write(std::span<const std::uint8_t> bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::write(fd_, bytes.data(), bytes.size());
    if (n < 0) {
      if (errno == EINTR) continue;
      fail("write", device_);
    }
    bytes = bytes.subspan(static_cast<std::size_t>(n));
  }
}

void SerialPort::flush_input() {
  ::tcflush(fd_, TCIFLUSH);
  pending_.clear();
}

void SerialPort::write_line(std::string_view line) {
  std::string s(line);
  s += '\n';
  write(std::span(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

std::optional<std::string> SerialPort::read_line(std::chrono::milliseconds timeout) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    const std::size_t nl = pending_.find('\n');
    if (nl != std::string::npos || pending_.size() >= kMaxLine) {
      const std::size_t cut = nl != std::string::npos ? nl : kMaxLine;
      std::string line = pending_.substr(0, cut);
      pending_.erase(0, nl != std::string::npos ? cut + 1 : cut);
      while (!line.empty() && line.back() == '\r') line.pop_back();
      return line;
    }
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    std::uint8_t chunk[256];
    const std::size_t n = read(chunk, left);
    pending_.append(reinterpret_cast<const char*>(chunk), n);
  }
}

}  // namespace mmeloc::radar_driver
