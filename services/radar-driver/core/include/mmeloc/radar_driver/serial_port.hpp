#pragma once
// A POSIX serial port (termios) in raw 8N1 mode without flow control: the IWR1843's CLI port
// (115200 baud) and data port (921600 baud). Reads wait with poll(), never by sleeping.

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>

#include "mmeloc/radar_driver/cfg_sender.hpp"

namespace mmeloc::radar_driver {

class SerialPort final : public LinePort {
 public:
  /// Opens `device` (e.g. /dev/ttyACM0) at `baud`; throws std::system_error if it cannot be
  /// opened or configured, std::invalid_argument for a baud rate termios does not offer.
  SerialPort(const std::string& device, int baud);
  ~SerialPort() override;
  SerialPort(const SerialPort&) = delete;
  SerialPort& operator=(const SerialPort&) = delete;
  SerialPort(SerialPort&& other) noexcept;
  SerialPort& operator=(SerialPort&& other) noexcept;

  /// Reads what is available, waiting up to `timeout` for the first byte; 0 on timeout.
  std::size_t read(std::span<std::uint8_t> out, std::chrono::milliseconds timeout);
  /// Writes all of `bytes` (blocking).
  void write(std::span<const std::uint8_t> bytes);
  /// Discards bytes received but not read yet.
  void flush_input();

  /// Writes `line` + "\n".
  void write_line(std::string_view line) override;
  /// Next line ("\r" and "\n" stripped); a line longer than 4096 bytes is returned in pieces.
  std::optional<std::string> read_line(std::chrono::milliseconds timeout) override;

  const std::string& device() const { return device_; }
  int native_handle() const { return fd_; }

 private:
  void close_fd();

  std::string device_;
  int fd_ = -1;
  std::string pending_;  ///< received bytes not yet returned as a line
};

}  // namespace mmeloc::radar_driver
