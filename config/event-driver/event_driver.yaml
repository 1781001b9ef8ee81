# The event-driver's configuration: which source feeds the events, how they are sliced and paced,
# and the simulated camera (the default source). Keys and units: services/event-driver/README.md,
# "Simulated camera". Relative paths are resolved against this file's folder.
version: 1
source: sim                   # sim | raw | text
file:
  path: ""                    # RAW (EVT 3.0 / 2.0) or text recording, for source raw | text
slice_us: 1000                # [us] events are published in slices of this length
replay:
  pacing: realtime            # realtime | fast | rate
  rate_factor: 1.0            # [-] speed-up when pacing is rate (2 = twice real time)
sim:
  scenario_file: ../scenarios/indoor_default.yaml
  calibration_file: ../calibration/pad_default.yaml
  seed: 1                     # world and sensor seed (the scenario files' own default is 1)
  start_s: 0.0                # [s] scenario time of the first slice
  camera:
    time_step_us: 8000        # [us] scene geometry sampled this often (blade crossings exact)
    pixel:
      contrast_on: 0.25       # [log intensity] nominal ON threshold (IMX636 default: ~25-30 %)
      contrast_off: 0.25      # [log intensity] nominal OFF threshold
      mismatch_sigma: 0.04    # [-] per-pixel threshold spread, relative
      refractory_us: 100.0    # [us] dead time after an event
    photoreceptor:
      enabled: true
      cutoff_hz: 135.0        # [Hz] low-pass cutoff at reference_lux
      reference_lux: 100.0    # [lx] white-equivalent irradiance of cutoff_hz
      intensity_exponent: 0.5 # [-] cutoff ~ irradiance^exponent
      min_cutoff_hz: 5.0      # [Hz]
      max_cutoff_hz: 5000.0   # [Hz] circuit limit in bright light
      dark_lux: 0.5           # [lx] dark current, white-equivalent
    shot_noise:
      enabled: true
      electrons_per_lux_s: 5000.0   # [e/(lx s)] photo-electrons per white-equivalent lux
    background_activity:
      rate_hz: 0.8            # [Hz/pixel] at reference_lux, both polarities
      reference_lux: 400.0    # [lx] scene illuminance of rate_hz
      illumination_exponent: 0.5   # [-] rate ~ (reference_lux / lux)^exponent
      on_fraction: 0.5        # [0..1]
    hot_pixels:
      count: 20
      min_rate_hz: 100.0      # [Hz] log-uniform rates
      max_rate_hz: 1000.0     # [Hz]
    drone_appearance:
      fuselage_length_fraction: 0.55   # [-] of the body box length
      fuselage_width_fraction: 0.25    # [-] of the body box width
      arm_width_m: 0.012               # [m]
      hub_radius_fraction: 0.15        # [-] motor disc radius / rotor radius
      root_chord_fraction: 0.20        # [-] blade chord at the motor / rotor radius
      tip_chord_fraction: 0.08         # [-] blade chord at the tip / rotor radius
    radiometry:
      indoor_underside_lighting: 0.5   # [-] lighting of objects' downward faces / room light
      sky_luminance_factor: 1.0        # [-] sky radiance / white surface under the scene lux
