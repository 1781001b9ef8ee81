#include "mmeloc/radar_driver/cfg_sender.hpp"

#include <fstream>
#include <sstream>

#include "mmeloc/radar_driver/chirp_config.hpp"

namespace mmeloc::radar_driver {

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t' || s.front() == '\r')) {
    s.remove_prefix(1);
  }
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) {
    s.remove_suffix(1);
  }
  return s;
}

// The CLI may print its prompt without a line end, so a verdict can arrive glued behind it
// ("mmwDemo:/>Done"): look at what follows the last prompt.
std::string_view after_prompt(std::string_view s) {
  const std::size_t p = s.rfind(":/>");
  return p == std::string_view::npos ? s : trim(s.substr(p + 3));
}

}  // namespace

const CfgCommandReply* CfgSendResult::first_failure() const {
  for (const CfgCommandReply& r : replies) {
    if (r.status != CfgCommandReply::Status::kDone) return &r;
  }
  return nullptr;
}

const char* to_string(CfgCommandReply::Status status) {
  switch (status) {
    case CfgCommandReply::Status::kDone:
      return "done";
    case CfgCommandReply::Status::kError:
      return "error";
    case CfgCommandReply::Status::kNotRecognized:
      return "not recognized";
    case CfgCommandReply::Status::kTimeout:
      return "timeout";
    case CfgCommandReply::Status::kNoVerdict:
      return "no verdict";
  }
  return "unknown";
}

CfgSendResult send_cfg(LinePort& port, std::string_view cfg_text, const CfgSendOptions& options) {
  using Clock = std::chrono::steady_clock;
  CfgSendResult result;
  result.ok = true;
  for (const CfgCommandLine& cmd : cfg_command_lines(cfg_text)) {
    CfgCommandReply& r = result.replies.emplace_back();
    r.line = cmd.line;
    r.command = cmd.text;
    port.write_line(cmd.text);
    const Clock::time_point deadline = Clock::now() + options.reply_timeout;
    r.status = CfgCommandReply::Status::kNoVerdict;
    for (int n = 0; n < options.max_reply_lines; ++n) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
      if (left.count() <= 0) {
        r.status = CfgCommandReply::Status::kTimeout;
        break;
      }
      std::optional<std::string> line = port.read_line(left);
      if (!line) {
        r.status = CfgCommandReply::Status::kTimeout;
        break;
      }
      r.reply.push_back(*line);
      const std::string_view s = after_prompt(trim(*line));
      if (s == "Done") {
        r.status = CfgCommandReply::Status::kDone;
        break;
      }
      if (s.substr(0, 5) == "Error") {
        r.status = CfgCommandReply::Status::kError;
        break;
      }
      // SDK 3.x cli.c: "'%s' is not recognized as a CLI command", then only the prompt.
      if (s.find("is not recognized") != std::string_view::npos) {
        r.status = CfgCommandReply::Status::kNotRecognized;
        break;
      }
    }
    if (r.status != CfgCommandReply::Status::kDone) {
      result.ok = false;
      if (options.stop_on_error) break;
    }
  }
  return result;
}

bool is_rejection(CfgCommandReply::Status status) {
  return status == CfgCommandReply::Status::kError ||
         status == CfgCommandReply::Status::kNotRecognized;
}

std::string describe_failure(std::string_view cfg_name, const CfgCommandReply& reply,
                             const CfgSendOptions& options) {
  std::string s(cfg_name);
  s += ":" + std::to_string(reply.line) + ": ";
  const std::string cmd = "\"" + reply.command + "\"";
  switch (reply.status) {
    case CfgCommandReply::Status::kDone:
      return s + cmd + " accepted";
    case CfgCommandReply::Status::kError:
      return s + "sensor refused " + cmd + ": \"" + std::string(trim(reply.reply.back())) + "\"";
    case CfgCommandReply::Status::kNotRecognized:
      return s + "sensor does not know " + cmd + ": \"" + std::string(trim(reply.reply.back())) +
             "\"";
    case CfgCommandReply::Status::kTimeout:
      s += "no \"Done\" for " + cmd + " within " + std::to_string(options.reply_timeout.count()) +
           " ms";
      break;
    case CfgCommandReply::Status::kNoVerdict:
      s += "no \"Done\" for " + cmd + " in " + std::to_string(options.max_reply_lines) +
           " reply lines";
      break;
  }
  if (reply.reply.empty()) return s + " (no reply at all)";
  return s + " (last reply \"" + std::string(trim(reply.reply.back())) + "\")";
}

CfgSendResult send_cfg_file(LinePort& port, const std::string& cfg_file, CfgSendOptions options) {
  std::ifstream in(cfg_file);
  if (!in) throw std::runtime_error(cfg_file + ": cannot be read");
  std::stringstream text;
  text << in.rdbuf();
  options.stop_on_error = true;
  CfgSendResult result = send_cfg(port, text.str(), options);
  if (const CfgCommandReply* f = result.first_failure()) {
    throw CfgSendError(describe_failure(cfg_file, *f, options), *f);
  }
  return result;
}

}  // namespace mmeloc::radar_driver
