# mmeloc-flight-link against mmeloc-flight-link-sim-fc (config/flight-link/sim_fc.yaml) on this
# host: the simulated FC's clock is scenario time, which is the simulated pad's clock (fc_boot).
version: 1
link:
  transport: udp
  udp:
    bind_address: 127.0.0.1
    bind_port: 14540             # [port] sim_fc.yaml sends here
    remote_address: 127.0.0.1
    remote_port: 14580           # [port] sim_fc.yaml listens here
  serial:
    device: /dev/null
    baud: 921600
mavlink:
  own_system_id: 1
  own_component_id: 191
  fc_system_id: 1
  fc_component_id: 1
  heartbeat_rate_hz: 1.0
  link_timeout_s: 3.0
output:
  landing_target_max_rate_hz: 150.0
  target_num: 0
  send_vision_position: false
  vision_position_max_rate_hz: 30.0
  local_position_max_extrapolation_s: 0.2
  max_serial_utilisation: 0.95
frames:
  heading_W_x_deg: 90.0          # must match sim_fc.yaml
input:
  imu_source: auto
  attitude_max_age_s: 0.1
  clock: fc_boot
