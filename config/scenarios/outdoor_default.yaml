# The paper's outdoor default (section 6.1): DJI M30T, zigzag over 3 m x 2 m at 5-6 m, open test
# site.
# Differs from indoor_default.yaml in: drone model (dji_m30t, with its real rotor geometry below),
# altitude_m [5, 6], outdoor scene (ground only, no room or mesh, 20000 lx), duration 30 s.
version: 1
description: "outdoor default: M30T, zigzag 3 x 2 m at 5-6 m, medium speed, daylight, ground only"
seed: 1
duration_s: 30.0            # [s]

drone:
  model: dji_m30t
  # The catalogue's M30T fits four 0.16 m discs into the paper's 0.49 x 0.61 m, which DJI quotes
  # *without* propellers: its discs then overlap front-to-back and side-to-side into one blob in
  # the image (no rotor structure to see). The real airframe: 668 mm diagonal wheelbase (hubs at
  # +-0.19 m x +-0.275 m, the 470 x 585 mm body's proportions), ~17-inch (0.42 m) two-blade
  # propellers: left and right discs 0.13 m apart, front and rear overlapping by 0.04 m (as on
  # the real stacked arms). Footprint with the propellers 0.80 x 0.97 m.
  size_m: [0.80, 0.97, 0.22]  # [m] with the propellers
  rotor_radius_m: 0.21        # [m]
  rotors:                     # quad-X, hubs in the rotor plane (top of the 0.22 m body)
    - {position_m: [0.19, -0.275, 0.11], spin: ccw}   # front right
    - {position_m: [-0.19, 0.275, 0.11], spin: ccw}   # rear left
    - {position_m: [0.19, 0.275, 0.11], spin: cw}     # front left
    - {position_m: [-0.19, -0.275, 0.11], spin: cw}   # rear right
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
