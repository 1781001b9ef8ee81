# The two-pad airport on a network without multicast: every participant is a client of one Fast
# DDS Discovery Server (`fastdds discovery`, Debian's fastdds-tools) on the airport server, which
# the launcher (or the compose file's airport-discovery-server container) starts first.
#   mmeloc-launch compose config/airport/two_pads_discovery_server.yaml \
#       -o deploy/docker-compose.discovery-server.yml
version: 1
name: two-pads-ds
domain_id: 0
discovery:
  mode: discovery-server
  address: 127.0.0.1          # the airport server's address on the pads' network
  port: 11811                 # UDP
  launch_server: true
statistics: true              # Fast DDS statistics topics for eProsima Fast DDS Monitor
log_dir: log/two-pads-ds
restart:
  policy: always
  max_restarts: 5
  backoff_initial_s: 1.0      # [s]
  backoff_max_s: 30.0         # [s]
  stable_after_s: 60.0        # [s]
  stop_timeout_s: 10.0        # [s]
pad_defaults:
  pad_config: config/pads/pad_A.yaml
  calibration: config/calibration/pad_default.yaml
  hardware: true
  services:
    - {name: radar-driver}
    - {name: event-driver}
    - {name: tracker}
    - {name: optimizer}
pads:
  - {id: A, pad_config: config/pads/pad_A.yaml}
  - {id: B, pad_config: config/pads/pad_B.yaml}
airport_services:
  - {name: recorder}
