# Illumination: dusk, about 20 lx (civil twilight under an overcast sky is 3-30 lx).
# Differs from indoor_default.yaml in: scene.illuminance_lux (20).
version: 1
description: "illumination dusk: 20 lx, otherwise the indoor default"
seed: 1
duration_s: 25.0            # [s]

drone:
  model: dji_mini_3_pro
  rotor_rev_per_s_spread: 0.02   # [-] per-rotor speed spread, uniform +-2 %

trajectory:
  kind: zigzag
  speed: medium             # slow | medium | rapid, or mean_speed_mps
  yaw:
    mode: fixed
    initial_rad: 0.0        # [rad]
  center_m: [0.0, 0.0]      # [m] area centre over the pad (x, y in W)
  area_m: [3.0, 2.0]        # [m] extent along x (legs) and y (sweep)
  altitude_m: [3.0, 4.0]    # [m] band
  altitude_period_s: 12.0   # [s]
  legs_per_sweep: 6
  turn_overshoot_m: 0.4     # [m] distance a leg reversal travels beyond the straight leg

scene:
  environment: indoor
  illuminance_lux: 20.0     # [lx]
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
