# Square spiral (the paper's airport case study flew one at 30 m; here indoors): the square shrinks
# from 3 m to 1 m across while descending from 4 m to 3 m.
# Differs from indoor_default.yaml in: trajectory (kind square_spiral), duration 30 s.
version: 1
description: "square spiral: 3 m shrinking to 1 m across, 4 m down to 3 m, medium speed"
seed: 1
duration_s: 30.0            # [s]

drone:
  model: dji_mini_3_pro
  rotor_rev_per_s_spread: 0.02   # [-] per-rotor speed spread, uniform +-2 %

trajectory:
  kind: square_spiral
  speed: medium
  yaw:
    mode: fixed
    initial_rad: 0.0        # [rad]
  center_m: [0.0, 0.0]      # [m]
  half_side_m: [1.5, 0.5]   # [m] start, end
  altitude_m: [4.0, 3.0]    # [m] start, end
  corner_fraction: 0.5      # share of each side spent in the corner blend

scene:
  environment: indoor
  illuminance_lux: 400.0    # [lx]
  ground:
    reflectance: 0.3
    radar_reflectivity: 0.6
  room:
    size_m: [10.0, 8.0]     # [m] x, y, centred on the pad
    height_m: 6.0           # [m]
    wall_reflectance: 0.6
    wall_radar_reflectivity: 0.8
    ceiling_reflectance: 0.7
    ceiling_radar_reflectivity: 0.8
  ceiling_mesh:
    height_m: 5.0           # [m]
    cell_m: 0.05            # [m]
    wire_diameter_m: 0.002  # [m]
    reflectance: 0.5
    radar_reflectivity: 0.3
  boxes: []

distractors: []

occlusion:
  fraction: 0.0
  side: "+x"

imu:
  rate_hz: 400.0                    # [Hz]
  noise: true
  accel_noise_density: 2.0e-3       # [m/s^2/sqrt(Hz)]
  gyro_noise_density: 1.7e-4        # [rad/s/sqrt(Hz)]
  accel_bias_mps2: [0.05, -0.03, 0.08]        # [m/s^2]
  gyro_bias_rad_per_s: [0.002, -0.001, 0.003]  # [rad/s]
