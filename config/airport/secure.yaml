# The secure deployment profile of the main job: config/airport/default.yaml with DDS Security on
# for every service and the recorder (deploy/security/README.md). Each runs with its own identity
# ("A/tracker", "airport/recorder") and least-privilege permissions; a service without its files
# refuses to start, and the launcher refuses to start anything when one is missing.
#   bash deploy/security/make-certs.sh --out deploy/security/out --pads A
#   mmeloc-launch run config/airport/secure.yaml --var duration=12 --var recording=x.bag --duration 18
version: 1
name: secure
domain_id: 0
discovery:
  mode: multicast
statistics: false             # true: Fast DDS statistics topics for eProsima Fast DDS Monitor
# [s] between service starts. Secured participants that authenticate with one another all at once
# can, with Debian 12's Fast DDS 2.9.1, leave a pair whose handshake never completes (a data race
# fixed upstream in 2.9.2, eProsima/Fast-DDS#3362): started 1 s apart they rarely do. A service
# whose handshake with a peer stalls for 12 s restarts itself (exit 75, see restart below).
start_interval_s: 1.0
restart:
  policy: on-failure          # always | on-failure | never
  max_restarts: 3
  backoff_initial_s: 0.5      # [s] doubled after each failure
  backoff_max_s: 8.0          # [s]
  stable_after_s: 30.0        # [s] a run this long forgives earlier failures
  stop_timeout_s: 5.0         # [s] SIGTERM, then SIGKILL
vars:
  - {name: duration, value: "12"}   # [s] sensor time the sources publish
  - {name: recording, value: "recordings/main-job.bag"}  # the recorder's bag (must not exist)
  - {name: security_dir, value: "deploy/security/out"}   # make-certs.sh --out
pad_defaults:
  pad_config: config/pads/pad_A.yaml
  calibration: config/calibration/pad_default.yaml
  services:
    - {name: tracker}
    - {name: optimizer}
    # The drone's flight controller, simulated (a PX4 flying the scenario's drone): its IMU
    # reaches the optimizer through flight-link, every location goes back as LANDING_TARGET.
    - {name: flight-link, config: config/flight-link/flight_link_sim.yaml}
    - {name: flight-link-sim-fc, extra_args: ["--duration", "${duration}"]}
    - {name: world-sim, extra_args: ["--duration", "${duration}", "--wait-subscribers", "1", "--no-imu"]}
    - {name: radar-driver, extra_args: ["--duration", "${duration}", "--wait-subscribers", "2"]}
    - {name: event-driver, extra_args: ["--duration", "${duration}", "--wait-subscribers", "2"]}
pads:
  - {id: A}
airport_services:
  # Records every topic of pad A for evaluation and replay (services/recorder/README.md).
  - name: recorder
    args: [record, --config, config/recorder/recorder.yaml, --pad-config, config/pads/pad_A.yaml,
           --pads, A, -o, "${recording}"]
security:
  dir: "${security_dir}"
