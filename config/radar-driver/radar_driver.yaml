# Radar driver (services/radar-driver/README.md): which source feeds it, where the devices and
# files are, and the raw-signal simulator's model. Every key is required; relative paths are
# relative to the working directory (the repository root for the shipped files).
version: 1
source: sim                   # uart | dca1000 | sim
chirp_cfg: config/radar/iwr1843_200hz.cfg           # TI CLI .cfg: sent to the sensor (uart), frame layout
processing: config/radar/processing_default.yaml    # host FMCW chain (dca1000, sim)
calibration: config/calibration/pad_default.yaml    # antenna layout, T_ER, T_WE

uart:                         # the IWR1843BOOST's XDS110 ports
  cli_device: /dev/ttyACM0    # CLI (configuration) port
  cli_baud: 115200            # [baud] the demo's CLI speed
  data_device: /dev/ttyACM1
  data_baud: 921600           # [baud]
  send_cfg: true              # send chirp_cfg line by line at start-up; each must answer "Done"
  cli_reply_timeout_s: 1.0    # [s] per command (sensorStart and flushCfg answer within ~0.1 s)

dca1000:                      # raw ADC capture replayed through the host chain
  file: data/radar/adc_data.bin
  loop: false

sim:                          # raw-signal simulator through the same host chain
  scenario: config/scenarios/indoor_default.yaml
  seed: 1
  start_time_s: 0.0           # [s] scenario time of the first frame
  realtime: true              # pace at the frame period (false: as fast as possible)
  radar_equation:
    noise_power_counts2: 16.0 # [counts^2] complex thermal noise per IF sample (4 counts rms)
    # 0.01 m^2 at 4 m on boresight: matched-filter SNR over 256 samples x 16 loops (0.82 ms) on
    # one virtual antenna. IWR1843 link budget: Pt G^2 lambda^2 sigma T / ((4 pi)^3 R^4 k T0 F)
    # with 12 dBm TX, 10 dBi patches each way, lambda 3.79 mm, NF 14 dB: 35.6 dB; less ~2.5 dB
    # implementation loss (IF filter, ADC, feed lines) -> 33 dB, about 28.5 dB in the
    # Hann-windowed chain (the DJI Mini 3 Pro at 4 m).
    reference_snr_db: 33.0    # [dB]
    reference_rcs_m2: 0.01    # [m^2]
    reference_range_m: 4.0    # [m]
    element_pattern_exponent: 2.0   # one-way power cos^2 of the angle off boresight
    pattern_floor_db: -25.0   # [dB] one-way sidelobe floor in the front half-space
  drone:
    # share of the drone's RCS on the blades: thin plastic (1-2 mm, under lambda / 2, partly
    # transparent) against the metal motors, battery, PCB and gimbal of the body; taken 7.5 dB
    # below the body (an assumption; blade flashes are not modelled)
    blade_rcs_fraction: 0.15
    blade_point_radii: [0.55, 0.9]  # [1] points per blade, fractions of the radius
    aspect_exponent: 2.0      # centre lobe max(0, n . u_back)^p
    aspect_floor: 0.3         # [1]
    drift_sigma_db: 3.0       # [dB] centre weight random walk, stationary std
    drift_time_constant_s: 0.5  # [s]
  multipath:
    enabled: true
    centres: 2                # strongest body centres imaged per plane
    double_bounce: true
    bounce_loss_db: 3.0       # [dB] per bounce beyond the plane's reflectivity
    min_relative_db: -30.0    # [dB] weaker paths (relative to the direct return) are dropped
  clutter:
    fov_half_angle_deg: 60.0  # [deg]
    surface_reflectors: 60    # rays: walls, ceiling, ground, boxes (first hit)
    mesh_reflectors: 60       # on the ceiling mesh
    reflector_rcs_m2: 0.1     # [m^2] median at reflectivity 1
    rcs_spread_db: 6.0        # [dB] log-normal spread
    mesh_flutter_fraction: 0.5              # share of net patches fluttering in the air
    mesh_flutter_amplitude_m: [2.0e-3, 2.0e-2]   # [m]
    mesh_flutter_frequency_hz: [0.5, 4.0]        # [Hz]
    surface_vibrating_fraction: 0.05        # walls, ceiling, boxes: ducts and panels humming
    surface_vibration_amplitude_m: [1.0e-4, 1.0e-3]  # [m]
    surface_vibration_frequency_hz: [2.0, 20.0]      # [Hz]
    ceiling_fixtures: 12      # lamps, trays, ducts, pipes under the ceiling (indoor), static
    fixture_rcs_m2: 3.0       # [m^2] median
    fixture_drop_m: 0.3       # [m] below the ceiling
    plane_speculars: true     # the radar's image in the ceiling / mesh overhead (RCS pi d^2 rho)
  platform:                   # sensor platform micro-vibration along boresight
    vibration_rms_m: 1.5e-5   # [m]
    vibration_frequency_hz: [30.0, 120.0]  # [Hz] tones drawn in
    vibration_tones: 3
  labels:
    range_scale_bins: 1.5     # [range bins]
    velocity_scale_bins: 1.0  # [Doppler bins]
    angle_scale_deg: 10.0     # [deg]
    gate: 3.0                 # [1] normalised distance
  enable:
    drone: true
    propellers: true
    multipath: true
    clutter: true
    distractors: true
    other_drones: true
    noise: true
  max_dynamic_scatterers: 200
