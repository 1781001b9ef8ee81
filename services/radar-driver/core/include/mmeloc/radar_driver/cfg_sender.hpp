#pragma once
// Sends a .cfg to the sensor's CLI port the way TI's tools do: one command line at a time, each
// answered by the CLI (an echo of the command, possibly remarks such as "Ignored: ...", then
// "Done" or "Error <code>"; a command it does not know gets "'<name>' is not recognized as a CLI
// command" and nothing else) before the next is sent.

#include <chrono>
#include <optional>
#include <stdexcept>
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
  enum class Status {
    kDone,           ///< "Done"
    kError,          ///< "Error ..." (the command was understood and refused)
    kNotRecognized,  ///< "'x' is not recognized as a CLI command" (unknown to this firmware)
    kTimeout,        ///< no (complete) reply within the timeout
    kNoVerdict,      ///< max_reply_lines lines without a verdict
  };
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
/// reply. A reply line "Done" accepts the command, a line starting with "Error" or saying "is not
/// recognized" rejects it; other lines (the echo, the "mmwDemo:/>" prompt, remarks) are recorded
/// and skipped.
CfgSendResult send_cfg(LinePort& port, std::string_view cfg_text,
                       const CfgSendOptions& options = {});

const char* to_string(CfgCommandReply::Status status);

/// True when the sensor answered and refused (kError, kNotRecognized): the .cfg must be fixed.
/// False for a missing or endless reply (a port, cable or firmware problem).
bool is_rejection(CfgCommandReply::Status status);

/// One line for a command that did not get "Done": the .cfg's name and line, the command, and
/// what the sensor answered (its verdict line) or that it did not answer within `timeout`, e.g.
///   config/radar/x.cfg:14: sensor refused "channelCfg 15 7 0": "Error -1"
std::string describe_failure(std::string_view cfg_name, const CfgCommandReply& reply,
                             const CfgSendOptions& options = {});

/// The first command of a .cfg that the sensor did not accept, as thrown by send_cfg_file.
class CfgSendError : public std::runtime_error {
 public:
  CfgSendError(const std::string& what, CfgCommandReply reply)
      : std::runtime_error(what), reply_(std::move(reply)) {}
  const CfgCommandReply& reply() const { return reply_; }
  bool rejected() const { return is_rejection(reply_.status); }

 private:
  CfgCommandReply reply_;
};

/// Reads `cfg_file` and sends it with send_cfg (stopping at the first failure). Throws
/// std::runtime_error if the file cannot be read and CfgSendError (message from
/// describe_failure) if a command is not answered "Done"; returns the replies otherwise.
CfgSendResult send_cfg_file(LinePort& port, const std::string& cfg_file,
                            CfgSendOptions options = {});

}  // namespace mmeloc::radar_driver
