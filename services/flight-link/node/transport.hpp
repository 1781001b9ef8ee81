#pragma once
// Byte transports to the flight controller: a UDP socket or a serial port (termios, raw 8N1, no
// flow control). Reads block in poll() until data, the timeout, or wake() from another thread.

#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

namespace mmeloc::flight_link {

struct UdpParams;
struct SerialParams;

class ByteLink {
 public:
  virtual ~ByteLink();
  /// Waits up to `timeout` for input and reads it into `buf`. Returns the byte count (0 on
  /// timeout or wake()); `datagram` tells whether the bytes were one whole datagram.
  virtual std::size_t read(std::span<std::uint8_t> buf, std::chrono::milliseconds timeout,
                           bool& datagram) = 0;
  /// Sends `bytes`; false if they could not be sent (no peer yet, or an I/O error: counted by the
  /// caller).
  virtual bool write(std::span<const std::uint8_t> bytes) = 0;
  /// Makes a blocked read() return now.
  void wake();
  virtual std::string describe() const = 0;

 protected:
  ByteLink();
  int fd_ = -1;
  int wake_fd_ = -1;
  /// poll() on fd_ and wake_fd_; true when fd_ is readable.
  bool wait_readable(std::chrono::milliseconds timeout);
};

/// Throws std::system_error (naming the address or device) when it cannot be opened.
std::unique_ptr<ByteLink> open_udp(const UdpParams& params);
std::unique_ptr<ByteLink> open_serial(const SerialParams& params);

}  // namespace mmeloc::flight_link
