# Landing: hover, then a smooth descent onto the pad ending at rest 0.3 m above it (touchdown at
# about 14.7 s), then hold.
# Differs from indoor_default.yaml in: trajectory (kind descent from (0.8, -0.5, 4.0) m, slow),
# duration 20 s.
version: 1
description: "descent landing: hover, slow smooth descent to 0.3 m over the pad, hold"
seed: 1
duration_s: 20.0            # [s]

drone:
  model: dji_mini_3_pro
  rotor_rev_per_s_spread: 0.02   # [-] per-rotor speed spread, uniform +-2 %

trajectory:
  kind: descent
  speed: slow               # mean speed along the descent path
  yaw:
    mode: fixed
    initial_rad: 0.0        # [rad]
  start_m: [0.8, -0.5, 4.0] # [m] hover point before the descent
  touchdown_m: [0.0, 0.0]   # [m] over the pad centre
  touchdown_height_m: 0.3   # [m] end of the descent, above the pad
  start_time_s: 2.0         # [s] hover at start_m until then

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
