// GIVEN a bad configuration file WHEN a program starts with it THEN it stops with exit code 2 and
// one message naming the file, the line and the key.
#include <gtest/gtest.h>

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

namespace {

struct Result {
  int exit_code = -1;
  std::string output;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(CONFIG_CHECK_EXE) + " " + args + " 2>&1";
  Result r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) r.output += buf.data();
  const int status = pclose(p);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::string shipped_calibration() {
  std::ifstream in("config/calibration/pad_default.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string write_variant(const std::string& name, const std::string& from, const std::string& to) {
  std::string text = shipped_calibration();
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  const std::string path = ::testing::TempDir() + "/" + name + ".yaml";
  std::ofstream(path) << text;
  return path;
}

}  // namespace

TEST(ConfigCheckCli, GivenShippedCalibrationThenExitsZero) {
  const Result r = run("--calibration config/calibration/pad_default.yaml");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("calibration ok (1280x720"), std::string::npos) << r.output;
}

TEST(ConfigCheckCli, GivenMissingKeyThenExitTwoWithKeyPath) {
  const std::string f = write_variant("missing", "  fy: 1471.90 ", "  # fy removed ");
  const Result r = run("--calibration " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find(f + ":6: key 'camera.fy': missing required key in section 'camera'"),
            std::string::npos)
      << r.output;
}

TEST(ConfigCheckCli, GivenWrongTypeThenExitTwoWithExpectedType) {
  const std::string f = write_variant("type", "width: 1280", "width: wide");
  const Result r = run("--calibration " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("key 'camera.width': expected an integer [px], got 'wide'"),
            std::string::npos)
      << r.output;
}

TEST(ConfigCheckCli, GivenOutOfRangeThenExitTwoWithRange) {
  const std::string f = write_variant("range", "design_frequency_hz: 78.5e9", "design_frequency_hz: 5e12");
  const Result r = run("--calibration " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("key 'radar_antenna.design_frequency_hz': value 5e+12 [Hz] is out of range"),
            std::string::npos)
      << r.output;
}

TEST(ConfigCheckCli, GivenUnknownKeyThenExitTwoNamingIt) {
  const std::string f = write_variant("unknown", "  cx: 640.0", "  cx: 640.0\n  skew: 0.0");
  const Result r = run("--calibration " + f);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("key 'camera.skew': unknown key"), std::string::npos) << r.output;
}

TEST(ConfigCheckCli, GivenNonexistentFileThenExitTwo) {
  const Result r = run("--calibration /nonexistent.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
}
