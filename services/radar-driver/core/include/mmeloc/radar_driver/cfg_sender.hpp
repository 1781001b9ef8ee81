#pragma once
// Sends a .cfg to the sensor's CLI port the way TI's tools do: one command line at a time, each
// answered by the CLI (an echo of the command, possibly remarks such as "Ignored: ...", then
// "Done" or "Error <code>") before the next is sent.

#include <chrono>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace mmeloc::radar_driver {

/// A line-oriented port: the sensor's CLI UART, or a fake in tests.
class LinePort {
 public:
  virtual ~LinePort() = default;
  /// Sends `line` followed by a line end.
  virtual void write_line(std::string_view line) = 0;
  /// Next received line without its line end, or nullopt if none completes within `timeout`.
  virtual std::optional<std::string> read_line(std::chrono::milliseconds timeout) = 0;
};

struct CfgSendOptions {
  std::chrono::milliseconds reply_timeout{1000};  ///< [ms] per command, for the whole reply
  int max_reply_lines = 32;   ///< lines read per command before giving up (a chattering port)
  bool stop_on_error = true;  ///< stop at the first command that fails
};

/// The CLI's answer to one command.
struct CfgCommandReply {
  enum class Status { kDone, kError, kTimeout, kNoVerdict };
  int line = 0;         ///< 1-based line in the .cfg
  std::string command;  ///< as sent
  Status status = Status::kTimeout;
  std::vector<std::string> reply;  ///< every line received for it, the verdict last
};

struct CfgSendResult {
  bool ok = false;                       ///< every command sent got "Done"
  std::vector<CfgCommandReply> replies;  ///< in sending order (stops at a failure if asked)
  /// The first command that did not get "Done", or nullptr.
  const CfgCommandReply* first_failure() const;
};

/// Sends every command line of `cfg_text` (comments and blank lines skipped) and checks each
/// reply. A reply line "Done" accepts the command, a line starting with "Error" rejects it; other
/// lines (the echo, the "mmwDemo:/>" prompt, remarks) are recorded and skipped.
CfgSendResult send_cfg(LinePort& port, std::string_view cfg_text,
                       const CfgSendOptions& options = {});

const char* to_string(CfgCommandReply::Status status);

}  // namespace mmeloc::radar_driver
