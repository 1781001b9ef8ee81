# mmeloc-flight-link-sim-fc: a simulated PX4 autopilot on the default scenario's drone, talking
# to mmeloc-flight-link (config/flight-link/flight_link_sim.yaml) on this host.
version: 1
scenario: config/scenarios/indoor_default.yaml
udp:
  bind_address: 127.0.0.1
  bind_port: 14580              # [port] flight_link_sim.yaml sends here
  remote_address: 127.0.0.1
  remote_port: 14540            # [port] flight_link_sim.yaml listens here
fc:
  heading_W_x_deg: 90.0         # [deg] must match flight_link_sim.yaml (W = ENU)
  # The local NED origin (where the estimator initialised, e.g. the take-off point) 2 m east and
  # 1 m north of the pad, so that LANDING_TARGET's pad position (-1 N, -2 E, 0 D) is not zero.
  origin_W_m: [2.0, 1.0, 0.0]   # [m] in W
  attitude_rate_hz: 100.0       # [Hz] ATTITUDE; HIGHRES_IMU follows the scenario's IMU rate
  local_position_rate_hz: 50.0  # [Hz] LOCAL_POSITION_NED
  heartbeat_rate_hz: 1.0        # [Hz]
  system_id: 1
  component_id: 1               # MAV_COMP_ID_AUTOPILOT1
pacing:
  mode: realtime
duration_s: 0.0                 # [s] 0 = the whole scenario
