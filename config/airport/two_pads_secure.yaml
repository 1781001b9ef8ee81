# The secure deployment profile of config/airport/two_pads.yaml: DDS Security on for every service
# and the recorder, each with its own identity and permissions (deploy/security/README.md).
# Make the airport's certificates on the deployment host first (never commit them):
#   bash deploy/security/make-certs.sh --out deploy/security/out --pads "A B"
# deploy/docker-compose.secure.yml is generated from this file (the folder is mounted read-only at
# /etc/mmeloc/security in every container):
#   mmeloc-launch compose config/airport/two_pads_secure.yaml -o deploy/docker-compose.secure.yml
# Adding a pad is one line under `pads` (its pad_config defaults to pad_defaults.pad_config; the
# launcher passes --pad <id> --domain <domain_id> to every service, so one pad file serves many).
version: 1
name: two-pads-secure
domain_id: 0
discovery:
  mode: multicast
statistics: false             # true: Fast DDS statistics topics for eProsima Fast DDS Monitor
# [s] between service starts. Secured participants that authenticate with one another all at once
# can, with Debian 12's Fast DDS 2.9.1, leave a pair whose handshake never completes (a data race
# fixed upstream in 2.9.2, eProsima/Fast-DDS#3362): started 1 s apart they rarely do. A service
# whose handshake with a peer stalls for 12 s restarts itself (exit 75, see restart below).
start_interval_s: 1.0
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
security:
  dir: deploy/security/out    # relative to the repository root, like config/
