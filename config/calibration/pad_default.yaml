# Calibration of the default simulated pad: a Prophesee EVK4 HD (IMX636, 1280x720, 47 deg
# horizontal field of view) and a TI IWR1843 radar side by side on a platform at the pad's centre,
# both looking straight up. Keys and units: config/calibration/README.md.
version: 1
camera:
  width: 1280                 # [px]
  height: 720                 # [px]
  fx: 1471.90                 # [px] = 640 / tan(47 deg / 2)
  fy: 1471.90                 # [px] square pixels (4.86 um)
  cx: 640.0                   # [px]
  cy: 360.0                   # [px]
  distortion_k1_k2_p1_p2_k3: [0.0, 0.0, 0.0, 0.0, 0.0]
# Radar frame R to camera frame E (p_E = T_ER p_R): the radar board sits 6 cm along the camera's
# +x, antenna plane 1 cm below the camera's optical centre, axes parallel.
T_ER:
  rotation_wxyz: [1.0, 0.0, 0.0, 0.0]
  translation_m: [0.06, 0.0, -0.01]
# IWR1843 antenna layout (TI IWR1843BOOST): four receivers lambda/2 apart along x; TX1 and TX3
# 2 lambda apart along x, TX2 lambda/2 above, giving 8 azimuth and 4 elevated virtual elements.
radar_antenna:
  design_frequency_hz: 78.5e9 # [Hz] centre of the 77-81 GHz band the spacings refer to
  tx:
    - position_half_lambda: [0.0, 0.0]   # TX1
    - position_half_lambda: [2.0, 1.0]   # TX2 (elevation)
    - position_half_lambda: [4.0, 0.0]   # TX3
  rx:
    - position_half_lambda: [0.0, 0.0]
    - position_half_lambda: [1.0, 0.0]
    - position_half_lambda: [2.0, 0.0]
    - position_half_lambda: [3.0, 0.0]
# Camera frame E in the pad's world frame W (p_W = T_WE p_E): W has its origin at the pad's centre
# on the ground, z up; the camera looks up (E's z = W's z) with image x along W's x, 5 cm high.
T_WE:
  rotation_wxyz: [1.0, 0.0, 0.0, 0.0]
  translation_m: [0.0, 0.0, 0.05]
# A second EVK4 HD 20 cm along the first camera's -x (the radar sits on its +x), axes parallel:
# only the evaluation's stereo baseline (EventDodge-D, `mmeloc-evaluate ... event-stereo`)
# simulates and uses it; the services use the first camera. Optional key.
second_camera:
  camera:
    width: 1280
    height: 720
    fx: 1471.90
    fy: 1471.90
    cx: 640.0
    cy: 360.0
    distortion_k1_k2_p1_p2_k3: [0.0, 0.0, 0.0, 0.0, 0.0]
  T_EE2:                      # p_E = T_EE2 p_E2: the second camera's pose in the first's frame
    rotation_wxyz: [1.0, 0.0, 0.0, 0.0]
    translation_m: [-0.20, 0.0, 0.0]
