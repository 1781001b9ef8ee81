#pragma once
// The airport's certificates, made once per test program by deploy/security/make-certs.sh (pads A
// and B), and participant settings of one "<pad>/<service>" instance with or without them.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mmeloc/dds/participant.hpp>
#include <mmeloc/dds/profiles.hpp>
#include <sstream>
#include <string>

#include "mmeloc/msg/RadarScanPubSubTypes.h"

namespace mmeloc::dds {

inline std::filesystem::path g_certs;  // made once for the suite

inline std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class DdsSecurity : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    g_certs = std::filesystem::temp_directory_path() / ("mmeloc-certs-" + std::to_string(getpid()));
    const std::string cmd = "bash deploy/security/make-certs.sh --out " + g_certs.string() +
                            " --pads 'A B' > /dev/null";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  }
  static void TearDownTestSuite() { std::filesystem::remove_all(g_certs); }

  void SetUp() override { domain_ = static_cast<int>(getpid() % 150) + 60; }

  ParticipantConfig config(const std::string& pad, const std::string& service,
                           bool secure = true) const {
    ParticipantConfig c{.qos_file = shipped_qos_file(),
                        .profile = std::string(profiles::kParticipantLocal),
                        .domain_id = domain_,
                        .name = pad + "/" + service,
                        .security = std::nullopt};
    if (secure) c.security = SecurityFiles::in_directory(g_certs, pad, service);
    return c;
  }

  /// A copy of the airport's files in `g_certs/<name>`, for a test to alter without touching them.
  static std::filesystem::path copy_of_certs(const std::string& name) {
    const std::filesystem::path dir = g_certs / name;
    std::filesystem::create_directories(dir);
    for (const auto& f : std::filesystem::directory_iterator(g_certs)) {
      if (f.is_regular_file()) std::filesystem::copy_file(f.path(), dir / f.path().filename());
    }
    return dir;
  }

  static msg::RadarScan scan(std::uint64_t seq) {
    msg::RadarScan s;
    s.header().seq(seq);
    s.header().pad_id("A");
    return s;
  }

  int domain_ = 0;
};

}  // namespace mmeloc::dds
