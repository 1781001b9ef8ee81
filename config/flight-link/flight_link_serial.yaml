# mmeloc-flight-link over a serial port (termios, 8N1, no flow control).
# The DDS identity comes from the pad file (--pad-config). Keys and units:
# services/flight-link/README.md.
version: 1
link:
  transport: serial              # udp | serial
  udp:
    bind_address: 0.0.0.0        # receive the FC's stream here
    bind_port: 14540             # [port] PX4's onboard/offboard link sends to 14540
    remote_address: ''           # '' = answer the first sender (the FC or its radio bridge)
    remote_port: 0
  serial:
    device: /dev/ttyUSB0         # the FC TELEM port
    baud: 921600                 # [baud] 8N1; 150 Hz LANDING_TARGET needs >= 115200
mavlink:
  own_system_id: 1               # a companion takes the vehicle's system id
  own_component_id: 191          # MAV_COMP_ID_ONBOARD_COMPUTER
  fc_system_id: 1                # frames from any other system or component are ignored
  fc_component_id: 1             # MAV_COMP_ID_AUTOPILOT1
  heartbeat_rate_hz: 1.0         # [Hz] our HEARTBEAT
  link_timeout_s: 3.0            # [s] no FC HEARTBEAT this long = link lost (health ERROR)
output:
  landing_target_max_rate_hz: 150.0   # [Hz] faster fixes are dropped (counted)
  target_num: 0
  send_vision_position: false         # also VISION_POSITION_ESTIMATE (EV yaw fusion off!)
  vision_position_max_rate_hz: 30.0   # [Hz]
  local_position_max_extrapolation_s: 0.2  # [s] vehicle position used around a fix's time
  max_serial_utilisation: 0.95        # share of the serial line our output may take
frames:
  heading_W_x_deg: 90.0          # [deg] pad frame W's x axis, clockwise from north (90: W = ENU)
input:
  imu_source: auto               # auto (HIGHRES_IMU once seen, else SCALED_IMU) | highres | scaled
  attitude_max_age_s: 0.1        # [s] ATTITUDE older than this: ImuSample without orientation
  clock: host_monotonic          # FC time -> host monotonic by the smallest arrival offset
