#pragma once
// A serial line for the sensors' and the flight controller's UARTs (the IWR1843's CLI and data
// ports, a PX4 TELEM port): raw 8N1, no flow control, no echo or line editing, reads that return
// what is there (waiting is the caller's poll()). One place for the termios details and the line
// rates termios offers, so a driver and its configuration check agree on them.

#include <span>
#include <string>

namespace mmeloc::io {

/// The line rates [baud] termios offers (Linux), ascending.
std::span<const int> supported_bauds();
bool is_supported_baud(int baud);

/// Opens `device` (e.g. /dev/ttyACM0) at `baud` in raw 8N1 mode and returns its file descriptor
/// (O_CLOEXEC, O_NOCTTY; O_NONBLOCK when `nonblocking`; VMIN = VTIME = 0), with pending input
/// discarded. Throws std::invalid_argument for a rate termios does not offer, std::system_error
/// naming the device when it cannot be opened or configured.
int open_raw_serial(const std::string& device, int baud, bool nonblocking = false);

}  // namespace mmeloc::io
