#include "transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <mutex>
#include <system_error>

#include "mmeloc/flight_link/params.hpp"
#include "mmeloc/io/serial.hpp"

namespace mmeloc::flight_link {

namespace {

[[noreturn]] void throw_errno(const std::string& what) {
  throw std::system_error(errno, std::generic_category(), what);
}

sockaddr_in make_addr(const std::string& address, int port, const std::string& what) {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    throw std::system_error(EINVAL, std::generic_category(),
                            what + ": bad IPv4 address '" + address + "'");
  }
  return a;
}

class UdpTransport final : public ByteLink {
 public:
  explicit UdpTransport(const UdpParams& p) {
    desc_ = "udp " + p.bind_address + ":" + std::to_string(p.bind_port);
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0) throw_errno("socket");
    const sockaddr_in local = make_addr(p.bind_address, p.bind_port, "udp.bind_address");
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&local), sizeof local) != 0) {
      throw_errno("bind " + p.bind_address + ":" + std::to_string(p.bind_port));
    }
    if (!p.remote_address.empty()) {
      peer_ = make_addr(p.remote_address, p.remote_port, "udp.remote_address");
      has_peer_ = true;
      fixed_peer_ = true;
      desc_ += " -> " + p.remote_address + ":" + std::to_string(p.remote_port);
    } else {
      desc_ += " -> first sender";
    }
  }

  std::size_t read(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout,
                   bool& datagram) override {
    datagram = true;
    if (!wait_readable(timeout)) return 0;
    sockaddr_in from{};
    socklen_t len = sizeof from;
    const ssize_t n =
        ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR || errno == ECONNREFUSED) return 0;
      throw_errno("recvfrom");
    }
    if (!fixed_peer_) {
      std::lock_guard<std::mutex> lock(peer_mutex_);
      peer_ = from;
      has_peer_ = true;
    }
    return static_cast<std::size_t>(n);
  }

  bool write(std::span<const std::uint8_t> bytes) override {
    sockaddr_in to{};
    {
      std::lock_guard<std::mutex> lock(peer_mutex_);
      if (!has_peer_) return false;
      to = peer_;
    }
    const ssize_t n = ::sendto(fd_, bytes.data(), bytes.size(), 0,
                               reinterpret_cast<const sockaddr*>(&to), sizeof to);
    return n == static_cast<ssize_t>(bytes.size());
  }

  std::string describe() const override { return desc_; }

 private:
  std::string desc_;
  std::mutex peer_mutex_;
  sockaddr_in peer_{};
  bool has_peer_ = false;
  bool fixed_peer_ = false;
};

class SerialTransport final : public ByteLink {
 public:
  explicit SerialTransport(const SerialParams& p) {
    desc_ = "serial " + p.device + " " + std::to_string(p.baud) + " baud 8N1";
    fd_ = io::open_raw_serial(p.device, p.baud, /*nonblocking=*/true);
  }

  std::size_t read(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout,
                   bool& datagram) override {
    datagram = false;  // a byte stream: frames may span reads
    if (!wait_readable(timeout)) return 0;
    const ssize_t n = ::read(fd_, buf.data(), buf.size());
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) return 0;
      throw_errno("read " + desc_);
    }
    return static_cast<std::size_t>(n);
  }

  bool write(std::span<const std::uint8_t> bytes) override {
    std::lock_guard<std::mutex> lock(write_mutex_);
    std::size_t done = 0;
    while (done < bytes.size()) {
      const ssize_t n = ::write(fd_, bytes.data() + done, bytes.size() - done);
      if (n < 0) {
        if (errno == EINTR) continue;
        if (errno == EAGAIN) {
          // The line is full: wait (bounded) until it drains rather than spin.
          pollfd pfd{fd_, POLLOUT, 0};
          if (::poll(&pfd, 1, 100) <= 0) return false;
          continue;
        }
        return false;
      }
      done += static_cast<std::size_t>(n);
    }
    return true;
  }

  std::string describe() const override { return desc_; }

 private:
  std::string desc_;
  std::mutex write_mutex_;
};

}  // namespace

ByteLink::ByteLink() {
  wake_fd_ = ::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK);
  if (wake_fd_ < 0) throw_errno("eventfd");
}

ByteLink::~ByteLink() {
  if (fd_ >= 0) ::close(fd_);
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

void ByteLink::wake() {
  const std::uint64_t one = 1;
  [[maybe_unused]] const ssize_t n = ::write(wake_fd_, &one, sizeof one);
}

bool ByteLink::wait_readable(std::chrono::milliseconds timeout) {
  pollfd fds[2] = {{fd_, POLLIN, 0}, {wake_fd_, POLLIN, 0}};
  const int rc = ::poll(fds, 2, static_cast<int>(timeout.count()));
  if (rc <= 0) return false;
  if (fds[1].revents & POLLIN) {
    std::uint64_t v;
    [[maybe_unused]] const ssize_t n = ::read(wake_fd_, &v, sizeof v);
  }
  return (fds[0].revents & POLLIN) != 0;
}

std::unique_ptr<ByteLink> open_udp(const UdpParams& params) {
  return std::make_unique<UdpTransport>(params);
}

std::unique_ptr<ByteLink> open_serial(const SerialParams& params) {
  return std::make_unique<SerialTransport>(params);
}

}  // namespace mmeloc::flight_link
