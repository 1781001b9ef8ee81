// Sending a .cfg command by command and checking each CLI reply, against a fake port scripted in
// the test and through a real termios SerialPort on a pseudo-terminal.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <deque>
#include <fstream>
#include <sstream>
#include <thread>

#include "mmeloc/radar_driver/cfg_sender.hpp"
#include "mmeloc/radar_driver/serial_port.hpp"

using namespace mmeloc::radar_driver;
using namespace std::chrono_literals;

namespace {

// A CLI that answers like the SDK 3.x demo: echo, optional remarks, verdict, prompt glued to the
// next line. Commands listed in `reject` get "Error -1", those in `mute` get no answer.
class FakeCli : public LinePort {
 public:
  std::vector<std::string> sent;
  std::vector<std::string> reject, mute;
  bool glue_prompt = false;

  void write_line(std::string_view line) override {
    const std::string cmd(line);
    sent.push_back(cmd);
    const std::string name = cmd.substr(0, cmd.find(' '));
    if (std::find(mute.begin(), mute.end(), name) != mute.end()) return;
    queue_.push_back((glue_prompt ? "mmwDemo:/>" : "") + cmd);
    if (name == "sensorStop") queue_.push_back("Ignored: Sensor is already stopped");
    const bool bad = std::find(reject.begin(), reject.end(), name) != reject.end();
    queue_.push_back(bad ? "Error -1" : "Done");
    if (!glue_prompt) queue_.push_back("mmwDemo:/>");
  }
  std::optional<std::string> read_line(std::chrono::milliseconds) override {
    if (queue_.empty()) return std::nullopt;
    std::string s = queue_.front();
    queue_.pop_front();
    return s;
  }

 private:
  std::deque<std::string> queue_;
};

const std::string kCfg =
    "% comment\n"
    "sensorStop\n"
    "flushCfg\n"
    "\n"
    "channelCfg 15 7 0\n"
    "profileCfg 0 77 7 5 57 0 0 70 1 256 5000 0 0 30\n"
    "sensorStart\n";

}  // namespace

TEST(CfgSender, GivenACliThatAcceptsEverythingThenEveryCommandIsSentOnceAndOk) {
  FakeCli cli;
  const CfgSendResult r = send_cfg(cli, kCfg);
  EXPECT_TRUE(r.ok);
  EXPECT_EQ(cli.sent, (std::vector<std::string>{"sensorStop", "flushCfg", "channelCfg 15 7 0",
                                                "profileCfg 0 77 7 5 57 0 0 70 1 256 5000 0 0 30",
                                                "sensorStart"}));
  ASSERT_EQ(r.replies.size(), 5u);
  EXPECT_EQ(r.replies[0].line, 2);
  EXPECT_EQ(r.replies[2].line, 5);
  EXPECT_EQ(r.replies[0].status, CfgCommandReply::Status::kDone);
  // the remark before "Done" is recorded
  EXPECT_EQ(r.replies[0].reply.at(1), "Ignored: Sensor is already stopped");
  EXPECT_EQ(r.first_failure(), nullptr);
}

TEST(CfgSender, GivenThePromptGluedToTheNextLineThenTheVerdictsAreStillRead) {
  FakeCli cli;
  cli.glue_prompt = true;
  EXPECT_TRUE(send_cfg(cli, kCfg).ok);
}

TEST(CfgSender, GivenAnErrorReplyThenSendingStopsThereAndNamesTheLine) {
  FakeCli cli;
  cli.reject = {"channelCfg"};
  const CfgSendResult r = send_cfg(cli, kCfg);
  EXPECT_FALSE(r.ok);
  ASSERT_NE(r.first_failure(), nullptr);
  EXPECT_EQ(r.first_failure()->line, 5);
  EXPECT_EQ(r.first_failure()->status, CfgCommandReply::Status::kError);
  EXPECT_EQ(cli.sent.size(), 3u);  // nothing after the failing command
  // unless asked to go on
  FakeCli cli2;
  cli2.reject = {"channelCfg"};
  CfgSendOptions go_on;
  go_on.stop_on_error = false;
  const CfgSendResult r2 = send_cfg(cli2, kCfg, go_on);
  EXPECT_FALSE(r2.ok);
  EXPECT_EQ(cli2.sent.size(), 5u);
}

TEST(CfgSender, GivenNoReplyThenTimeout) {
  FakeCli cli;
  cli.mute = {"flushCfg"};
  CfgSendOptions o;
  o.reply_timeout = 20ms;
  const CfgSendResult r = send_cfg(cli, kCfg, o);
  EXPECT_FALSE(r.ok);
  ASSERT_NE(r.first_failure(), nullptr);
  EXPECT_EQ(r.first_failure()->command, "flushCfg");
  EXPECT_EQ(r.first_failure()->status, CfgCommandReply::Status::kTimeout);
}

namespace {

// A pseudo-terminal: the test holds the master side, the SerialPort opens the slave device.
struct Pty {
  int master = -1;
  std::string slave;
  Pty() {
    master = posix_openpt(O_RDWR | O_NOCTTY);
    if (master < 0 || grantpt(master) != 0 || unlockpt(master) != 0) return;
    slave = ptsname(master);
  }
  ~Pty() {
    if (master >= 0) close(master);
  }
  std::string read_line(int timeout_ms) {
    std::string s;
    char c = 0;
    pollfd p{master, POLLIN, 0};
    while (poll(&p, 1, timeout_ms) > 0 && ::read(master, &c, 1) == 1) {
      if (c == '\n') return s;
      s += c;
    }
    return s;
  }
  void write(const std::string& s) {
    ASSERT_EQ(::write(master, s.data(), s.size()), static_cast<ssize_t>(s.size()));
  }
};

}  // namespace

TEST(SerialPort, GivenAPseudoTerminalThenLinesAndBytesGoBothWays) {
  Pty pty;
  if (pty.slave.empty()) GTEST_SKIP() << "no pseudo-terminal available";
  SerialPort port(pty.slave, 921600);
  // WHEN the port writes a line THEN it arrives with a line end
  port.write_line("sensorStop");
  EXPECT_EQ(pty.read_line(1000), "sensorStop");
  // WHEN the other side writes CRLF lines THEN read_line returns them without line ends
  pty.write("sensorStop\r\nDone\r\npartial");
  EXPECT_EQ(port.read_line(1000ms), "sensorStop");
  EXPECT_EQ(port.read_line(1000ms), "Done");
  // an incomplete line times out
  EXPECT_FALSE(port.read_line(30ms).has_value());
  pty.write(" line\n");
  EXPECT_EQ(port.read_line(1000ms), "partial line");
  // raw bytes
  std::uint8_t buf[16];
  EXPECT_EQ(port.read(buf, 20ms), 0u);
  pty.write(std::string("\x02\x01\x04\x03", 4));
  const std::size_t n = port.read(buf, 1000ms);
  ASSERT_GE(n, 1u);
  EXPECT_EQ(buf[0], 0x02);
}

TEST(SerialPort, GivenABadDeviceOrBaudThenItThrows) {
  EXPECT_THROW(SerialPort("/dev/does-not-exist-mmeloc", 115200), std::system_error);
  Pty pty;
  if (pty.slave.empty()) GTEST_SKIP() << "no pseudo-terminal available";
  EXPECT_THROW(SerialPort(pty.slave, 12345), std::invalid_argument);
}

TEST(CfgSender, GivenTheShippedCfgOverASerialPortThenEveryCommandIsAccepted) {
  Pty pty;
  if (pty.slave.empty()) GTEST_SKIP() << "no pseudo-terminal available";
  std::ifstream in("config/radar/iwr1843_200hz.cfg");
  std::stringstream ss;
  ss << in.rdbuf();
  SerialPort port(pty.slave, 115200);
  // The sensor side: echo each command and answer "Done" until sensorStart.
  std::thread sensor([&] {
    for (;;) {
      const std::string cmd = pty.read_line(2000);
      if (cmd.empty()) return;
      pty.write(cmd + "\r\nDone\r\nmmwDemo:/>");
      if (cmd == "sensorStart") return;
    }
  });
  const CfgSendResult r = send_cfg(port, ss.str());
  sensor.join();
  EXPECT_TRUE(r.ok) << (r.first_failure() ? r.first_failure()->command : "");
  EXPECT_EQ(r.replies.size(), 29u);
}
