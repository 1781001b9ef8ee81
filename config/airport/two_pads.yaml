# A two-pad airport: each pad's edge computer runs its sensors' drivers, the tracker and the
# optimizer; the airport server runs the recorder. Multicast discovery on the airport network.
# deploy/docker-compose.yml is generated from this file:
#   mmeloc-launch compose config/airport/two_pads.yaml -o deploy/docker-compose.yml
# Adding a pad is one line under `pads` (its pad_config defaults to pad_defaults.pad_config; the
# launcher passes --pad <id> --domain <domain_id> to every service, so one pad file serves many).
version: 1
name: two-pads
domain_id: 0
discovery:
  mode: multicast
statistics: false             # true: Fast DDS statistics topics for eProsima Fast DDS Monitor
log_dir: log/two-pads         # native runs: one log file per service
image: mmeloc:latest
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
  hardware: true              # containers get the radar's serial ports and the camera's USB
  services:
    - {name: radar-driver}
    - {name: event-driver}
    - {name: tracker}
    - {name: optimizer}
pads:
  - {id: A, pad_config: config/pads/pad_A.yaml, host: pad-a}
  - {id: B, pad_config: config/pads/pad_B.yaml, host: pad-b}
airport_services:
  - {name: recorder}
