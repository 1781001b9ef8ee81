# Rain over the open pad: a Mini 3 Pro on the indoor default's zigzag (3 x 2 m at 3-4 m) under a
# rain-darkened overcast sky, moderate rain falling through the camera's view. Raindrops are a
# structured background: each falls towards the upward-looking lens and streaks radially outward
# across the image (services/event-driver/README.md, rain model). The radar is left as it is: at
# 77 GHz, drops in a range cell of a few metres return about 30 dB less than the drone's
# 0.01 m^2, and the path loss through 10 m of 4 mm/h rain is ~0.02 dB.
# Differs from indoor_default.yaml in: outdoor scene (ground only), 5000 lx, rain 4 mm/h.
version: 1
description: "rain: Mini 3 Pro, zigzag 3 x 2 m at 3-4 m, outdoors under 4 mm/h of rain, 5000 lx"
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
  environment: outdoor
  illuminance_lux: 5000.0   # [lx] overcast sky in rain
  ground:
    reflectance: 0.15       # wet concrete
    radar_reflectivity: 0.7
  rain:
    rate_mm_per_h: 4.0      # [mm/h] moderate rain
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
