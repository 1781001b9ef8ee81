// GIVEN a pad file's dds settings and a node command line WHEN --pad / --domain / --security-dir
// are parsed and applied THEN they replace the file's values, and a bad pad id, domain or
// security folder is a configuration error naming the option.
#include <gtest/gtest.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <vector>

#include "mmeloc/config/reader.hpp"
#include "mmeloc/dds/node_cli.hpp"

using mmeloc::config::ConfigError;
using mmeloc::dds::NodeDdsConfig;
using mmeloc::dds::NodeDdsOverrides;

namespace {
NodeDdsConfig from_file() {
  NodeDdsConfig c;
  c.domain_id = 3;
  c.pad_id = "A";
  return c;
}

NodeDdsOverrides parse(std::vector<std::string> args) {
  CLI::App cli;
  NodeDdsOverrides o;
  mmeloc::dds::add_node_dds_options(cli, o);
  std::reverse(args.begin(), args.end());  // CLI11 takes a vector in reverse order
  cli.parse(args);
  return o;
}
}  // namespace

TEST(NodeDdsOverrides, GivenNoOptionsThenTheFileWins) {
  NodeDdsConfig c = from_file();
  parse({}).apply(c);
  EXPECT_EQ(c.pad_id, "A");
  EXPECT_EQ(c.domain_id, 3);
}

TEST(NodeDdsOverrides, GivenPadAndDomainThenTheyReplaceTheFile) {
  NodeDdsConfig c = from_file();
  parse({"--pad", "B7", "--domain", "0"}).apply(c);
  EXPECT_EQ(c.pad_id, "B7");
  EXPECT_EQ(c.domain_id, 0);
  EXPECT_EQ(c.partition(), "pad.B7");
}

TEST(NodeDdsOverrides, GivenWildcardPadThenConfigErrorNamesTheOption) {
  NodeDdsConfig c = from_file();
  try {
    parse({"--pad", "A*"}).apply(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "--pad");
    EXPECT_EQ(e.file(), "command line");
  }
  EXPECT_EQ(c.pad_id, "A");  // unchanged
}

TEST(NodeDdsOverrides, GivenDomainAbove232ThenConfigError) {
  NodeDdsConfig c = from_file();
  try {
    parse({"--domain", "233"}).apply(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "--domain");
    EXPECT_NE(std::string(e.what()).find("233"), std::string::npos) << e.what();
  }
  EXPECT_EQ(c.domain_id, 3);
}

TEST(NodeDdsOverrides, GivenSecurityDirThenEachParticipantUsesItsInstanceFiles) {
  NodeDdsConfig c = from_file();
  const std::string dir = testing::TempDir();
  parse({"--security-dir", dir}).apply(c);
  const auto p = c.participant("tracker");
  ASSERT_TRUE(p.security.has_value());
  EXPECT_EQ(p.security->identity_certificate.filename(), "identity_A_tracker.pem");
  EXPECT_EQ(p.security->permissions.filename(), "permissions_A_tracker.p7s");
  EXPECT_FALSE(from_file().participant("tracker").security.has_value());  // off without it
}

TEST(NodeDdsOverrides, GivenMissingSecurityDirThenConfigErrorNamesItAndTheScript) {
  NodeDdsConfig c = from_file();
  try {
    parse({"--security-dir", "/no/such/certs"}).apply(c);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "--security-dir");
    EXPECT_NE(std::string(e.what()).find("/no/such/certs"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("make-certs.sh"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(c.security_dir.empty());
}
