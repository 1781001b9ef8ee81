// The `dds:` section every node reads: valid values pass through, bad pad ids and profiles are
// configuration errors at their key.
#include "mmeloc/config/reader.hpp"
#include "mmeloc/dds/node_config.hpp"

#include <gtest/gtest.h>

using mmeloc::config::ConfigError;
using mmeloc::config::Document;
using mmeloc::dds::parse_node_dds_config;

TEST(NodeDdsConfig, GivenCompleteSectionThenParticipantAndPartitionFollow) {
  Document doc = Document::load_string(
      "dds:\n  domain_id: 7\n  pad_id: B2\n  qos_file: q.xml\n"
      "  participant_profile: mmeloc_participant_local\n",
      "n.yaml");
  const auto c = parse_node_dds_config(doc.root());
  EXPECT_NO_THROW(doc.finish());
  EXPECT_EQ(c.partition(), "pad.B2");
  const auto p = c.participant("tracker");
  EXPECT_EQ(p.domain_id, 7);
  EXPECT_EQ(p.name, "B2/tracker");
  EXPECT_EQ(p.profile, "mmeloc_participant_local");
  EXPECT_EQ(p.qos_file.string(), "q.xml");
}

TEST(NodeDdsConfig, GivenWildcardPadIdThenConfigErrorAtPadId) {
  Document doc = Document::load_string("dds:\n  domain_id: 0\n  pad_id: 'A*'\n", "n.yaml");
  try {
    parse_node_dds_config(doc.root());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key_path(), "dds.pad_id");
    EXPECT_EQ(e.line(), 3);
  }
}

TEST(NodeDdsConfig, GivenUnknownParticipantProfileThenConfigError) {
  Document doc = Document::load_string(
      "dds:\n  domain_id: 0\n  pad_id: A\n  participant_profile: estimate\n", "n.yaml");
  EXPECT_THROW(parse_node_dds_config(doc.root()), ConfigError);
}

TEST(NodeDdsConfig, GivenDomainOutOfRangeThenConfigError) {
  Document doc = Document::load_string("dds:\n  domain_id: 300\n  pad_id: A\n", "n.yaml");
  EXPECT_THROW(parse_node_dds_config(doc.root()), ConfigError);
}

TEST(NodeDdsConfig, GivenSecurityDirThenEachServiceGetsItsOwnIdentityAndPermissions) {
  Document doc = Document::load_string(
      "dds:\n  domain_id: 0\n  pad_id: B\n  security_dir: /etc/mmeloc/certs\n", "n.yaml");
  const auto c = parse_node_dds_config(doc.root());
  EXPECT_NO_THROW(doc.finish());
  const auto p = c.participant("tracker");
  ASSERT_TRUE(p.security.has_value());
  EXPECT_EQ(p.security->identity_certificate.string(), "/etc/mmeloc/certs/identity_B_tracker.pem");
  EXPECT_EQ(p.security->private_key.string(), "/etc/mmeloc/certs/identity_B_tracker.key");
  EXPECT_EQ(p.security->permissions.string(), "/etc/mmeloc/certs/permissions_B_tracker.p7s");
  EXPECT_EQ(p.security->governance.string(), "/etc/mmeloc/certs/governance.p7s");
  EXPECT_EQ(p.security->identity_ca.string(), "/etc/mmeloc/certs/identity_ca.pem");
  EXPECT_EQ(p.security->permissions_ca.string(), "/etc/mmeloc/certs/permissions_ca.pem");
  // Without the key: no security.
  Document plain = Document::load_string("dds:\n  domain_id: 0\n  pad_id: B\n", "n.yaml");
  EXPECT_FALSE(parse_node_dds_config(plain.root()).participant("tracker").security.has_value());
}
