# The paper's outdoor default (section 6.1): DJI M30T, zigzag over 3 m x 2 m at 5-6 m, open test
# site.
# Differs from indoor_default.yaml in: drone model (dji_m30t), altitude_m [5, 6], outdoor scene
# (ground only, no room or mesh, 20000 lx), duration 30 s.
version: 1
description: "outdoor default: M30T, zigzag 3 x 2 m at 5-6 m, medium speed, daylight, ground only"
seed: 1
duration_s: 30.0            # [s]

drone:
  model: dji_m30t
  rotor_rev_per_s_spread: 0.02   # [-] per-rotor speed spread, uniform +-2 %

trajectory:
  kind: zigzag
  speed: medium             # slow | medium | rapid, or mean_speed_mps
  yaw:
    mode: fixed
    initial_rad: 0.0        # [rad]
  center_m: [0.0, 0.0]      # [m] area centre over the pad (x, y in W)
  area_m: [3.0, 2.0]        # [m] extent along x (legs) and y (sweep)
  altitude_m: [5.0, 6.0]    # [m] band
  altitude_period_s: 12.0   # [s]
  legs_per_sweep: 6
  turn_overshoot_m: 0.4     # [m] distance a leg reversal travels beyond the straight leg

scene:
  environment: outdoor
  illuminance_lux: 20000.0  # [lx] overcast daylight
  ground:
    reflectance: 0.25       # concrete pad
    radar_reflectivity: 0.7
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
