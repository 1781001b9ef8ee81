# mmeloc-world-sim: publishes the simulated pad's ground truth and IMU (the flight controller's
# report) from the scenario world model.
version: 1
dds:
  domain_id: 0
  pad_id: A
  qos_file: config/qos/mmeloc_qos.xml
  participant_profile: mmeloc_participant
scenario: config/scenarios/indoor_default.yaml
ground_truth_rate_hz: 200.0   # [Hz]
publish_imu: true             # IMU rate comes from the scenario's imu section
pacing:
  mode: realtime              # realtime | fast | rate (then rate: sensor s per wall s)
