#include "mmeloc/dds/node_config.hpp"

#include "mmeloc/config/reader.hpp"
#include "mmeloc/dds/partition.hpp"

#include <algorithm>
#include <stdexcept>

namespace mmeloc::dds {

ParticipantConfig NodeDdsConfig::participant(const std::string& service) const {
  ParticipantConfig p;
  p.qos_file = qos_file;
  p.profile = participant_profile;
  p.domain_id = domain_id;
  p.name = pad_id + "/" + service;
  if (!security_dir.empty()) p.security = SecurityFiles::in_directory(security_dir, pad_id, service);
  return p;
}

std::string NodeDdsConfig::partition() const { return pad_partition(pad_id); }

NodeDdsConfig parse_node_dds_config(const config::Reader& root) {
  const config::Reader r = root.section("dds");
  NodeDdsConfig c;
  c.domain_id = r.required<int>("domain_id", {0, 232});
  c.pad_id = r.required<std::string>("pad_id");
  try {
    (void)pad_partition(c.pad_id);
  } catch (const std::exception& e) {
    r.fail("pad_id", e.what());
  }
  c.qos_file = r.optional<std::string>("qos_file", shipped_qos_file().string());
  std::vector<std::string> allowed(profiles::kParticipantProfiles.begin(),
                                   profiles::kParticipantProfiles.end());
  c.participant_profile = r.choice("participant_profile", allowed, std::string(profiles::kParticipant));
  c.security_dir = r.optional<std::string>("security_dir", "");
  return c;
}

NodeDdsConfig load_node_dds_config(const std::string& file) {
  return config::load<NodeDdsConfig>(file, 1, parse_node_dds_config);
}

}  // namespace mmeloc::dds
