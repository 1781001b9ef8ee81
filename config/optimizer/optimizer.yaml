# GAJO optimizer (paper §4.2, §5.1): noise model of the factors, robust loss, short-term tracking,
# the local window and its incremental solver, the IMU-driven adaptive scheme and the handling of
# missing modalities. Every key is required. Model and equations: services/optimizer/README.md.
version: 1

factors:
  # ET factor (eq. 12): box-centre noise per image axis. The tracker's box centre on a 1280x720
  # EVK4 jitters by about a pixel; 1.5 px leaves room for the box not being centred on the body.
  sigma_event_px: 1.5          # [px] sigma_ET
  # RT range factor (eq. 13): IWR1843 range resolution is 4.7 cm at 3.2 GHz sweep; a peak
  # interpolated on a drone's extended reflection scatters by a few cm.
  sigma_range_m: 0.05          # [m] sigma_D, range measured from the radar origin
  # RT direction factor (eq. 13): tangent-plane error of the unit direction v (radar frame), per
  # axis. 12 virtual elements give ~15 deg azimuth resolution; the peak is ~5x finer.
  sigma_direction_rad: 0.05    # [rad] sigma_v (about 2.9 deg)
  # RT translation factor (eq. 13): U_E between consecutive radar scans, per axis. It is the
  # difference of two radar points, so about sqrt(2) x their lateral noise at 3-4 m over one scan;
  # the tracker's smoothing makes it smaller. Its information overlaps the range/direction
  # factors of the same scans (see README, limits).
  sigma_translation_m: 0.05    # [m] sigma_U
  # Constant-velocity prior (eq. 11): white acceleration with this power spectral density; the
  # residual t2 - (1 + dt2/dt1) t1 + (dt2/dt1) t0 has sigma^2 = q dt2^2 (dt1 + dt2) / 3.
  # q = 4 m^2/s^3 means ~2 m/s of velocity change per second is unsurprising (landing manoeuvres).
  accel_psd: 4.0               # [m^2/s^3] q
  # Velocity prior of the second variable only (before two estimates define a velocity):
  # t1 - t0 ~ N(0, (sigma dt)^2 I).
  initial_speed_sigma_mps: 3.0 # [m/s]

robust:
  # On every measurement factor (ET, range, direction, translation), on the whitened residual.
  loss: huber                  # huber | cauchy
  scale: 3.0                   # [sigma] residuals beyond 3 sigma are down-weighted

short_term:
  max_iterations: 6            # [1] Gauss-Newton iterations on the newest variable (eq. 15)
  step_tolerance_m: 1.0e-10    # [m] stop when a step is shorter

window:
  size: 30                     # [variables] W: window of the local location optimisation (eq. 16)
  # Motion-aware adaptive scheme (§4.2.4): optimise [i-j, i] only when the IMU prediction from an
  # estimate at i-j misses the output by more than motion_threshold_m. false: optimise the whole
  # window after every measurement (fixed W), for comparison.
  adaptive: true
  motion_threshold_m: 0.03     # [m] Delta
  # Incremental solver (§5.1): a variable is re-linearised (and R re-factored from its first row
  # on) once its estimate has moved this far from its linearisation point, and the variables of a
  # robust factor outside the loss's quadratic region once its weight rho'(s) has changed by
  # relinearise_weight_tolerance (a frozen weight biases the solution to first order). At these
  # values the window's estimates equal a full Ceres solve of it to 1e-6 m after every step
  # (tests); 1e-3 m / 1e-4 / 2 rounds halve the cost and trail it by up to ~0.3 mm.
  relinearise_threshold_m: 1.0e-6       # [m]
  relinearise_weight_tolerance: 1.0e-5  # [1]
  max_relinearisations: 10     # [1] re-linearise + re-factor rounds per solve at most
  max_factor_span: 8           # [variables] a translation factor reaching further back is dropped

imu:
  timeout_s: 0.05              # [s] IMU older than this does not cover an interval
  buffer_s: 2.0                # [s] IMU history kept
  # Velocity at an estimate k: secant to the estimate m at least this much older, corrected by
  # the IMU (v_m = (x_k - x_m - dp) / T, v_k = v_m + dv), so the baseline can be long: estimate
  # noise divides by it.
  velocity_baseline_s: 0.2     # [s]

modalities:
  event_timeout_s: 0.05        # [s] no event box for this long: status without events
  radar_timeout_s: 0.1         # [s] no new radar scan for this long: status without radar
  lost_timeout_s: 1.0          # [s] no usable measurement for this long: Lost, track restarts
  radar_max_age_s: 0.02        # [s] radar scan further than this from the measurement is ignored

output:
  # When the tracker stops (both sensors silent, or the tracker itself down) the flight controller
  # still needs a location stream: after predict_after_s without a measurement the node publishes
  # constant-velocity predictions (growing covariance, status Degraded) at predict_rate_hz, until
  # lost_timeout_s makes the track Lost; one Lost output is published and then it waits.
  predict_after_s: 0.02        # [s] about 3 measurement periods at the slowest 150 Hz tracker
  predict_rate_hz: 200.0       # [Hz] above the flight controller's 150 Hz
