#pragma once
// The `dds:` section every service's YAML starts with: which domain and pad the node serves, and
// where its QoS profiles come from.
//
//   dds:
//     domain_id: 0                     # DDS domain of the airport, 0..232
//     pad_id: A                        # the pad this instance serves (partition pad.A)
//     qos_file: config/qos/mmeloc_qos.xml
//     participant_profile: mmeloc_participant
//     security_dir: /etc/mmeloc/certs  # optional: DDS Security with the files make-certs.sh wrote

#include <mmeloc/dds/participant.hpp>

#include <string>

namespace mmeloc::config {
class Reader;
}

namespace mmeloc::dds {

struct NodeDdsConfig {
  int domain_id = 0;
  std::string pad_id;                 ///< validated like pad_partition()
  std::string qos_file;               ///< relative paths are taken from the working directory
  std::string participant_profile{profiles::kParticipant};
  /// Empty: no DDS Security. Otherwise the folder of deploy/security/make-certs.sh's files; each
  /// service then uses identity_<pad>_<service>.* and permissions_<pad>_<service>.p7s.
  std::string security_dir;

  /// Participant settings for a node called `service` ("<pad>/<service>" in discovery), secured
  /// with the instance's files when security_dir is set.
  ParticipantConfig participant(const std::string& service) const;
  std::string partition() const;
};

/// Reads the `dds` section of `r` (required). A pad id that is not a valid partition name, or a
/// profile that is not a participant profile, is reported as a configuration error at its key.
NodeDdsConfig parse_node_dds_config(const config::Reader& r);

/// Loads a pad file (config/pads/*.yaml: `version: 1` and a `dds` section), which every service of
/// that pad shares so a pad's identity is written once. Throws config::ConfigError.
NodeDdsConfig load_node_dds_config(const std::string& file);

}  // namespace mmeloc::dds
