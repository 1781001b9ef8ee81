# CCT tracker (paper §4.1): SAE event filter, grid detection, Kalman box tracking, radar tracking
# model, consistency-instructed alignment, micro-motion bins, rotor-ellipse symmetry and the
# landing-drone choice. Every key is required. Model, stages and limits: services/tracker/README.md.
# Sized for the EVK4 HD (1280 x 720, fx = 1471.9 px) and 1 ms event slices; the sensor size comes
# from the calibration file.
version: 1

sae:
  # Burst thinning: a same-polarity event at a pixel less than T_k after the pixel's previous
  # event does not update t_r and is dropped. One edge crossing fires its burst within a few
  # hundred us; a 2-blade rotor at 140 rev/s passes a pixel every 3.6 ms.
  T_k_us: 1000            # [us] T_k
  # Neighbour support: kept only if one of the 8 neighbours fired less than T_n before. At the
  # EVK4's ~1 ev/px/s background rate an isolated noise event passes with probability ~8 x T_n
  # x 1/s = 3.2 %; a moving edge's neighbours fire within tens of us, but the sparse events of
  # a rotor disc's rim and the airframe's low-contrast edges come up to a blade pass (3.6 ms)
  # apart: T_n = 2 ms dropped 3 % of the drone's events on the simulated indoor default, 4 ms 1 %.
  T_n_us: 4000            # [us] T_n

grid:
  c_w_px: 16              # [px] c_w, cell width (80 cells across the EVK4)
  c_h_px: 16              # [px] c_h, cell height (45 cells down)
  # A cell is active with more kept events than this in the last c_dt: a rotor disc fills a
  # 16 x 16 cell with ~2 events/px per blade pass (hundreds per c_dt); kept noise gives ~0.
  c_thres_events: 20      # [events] c_thres
  c_dt_us: 5000           # [us] c_dt, counting window ending at the slice end
  link_radius_cells: 1    # [cells] 1 = the paper's 8-connectivity
  # A drone's left and right rotor pairs are separated by its quiet body (~0.4 x the pair's
  # width on a Mini 3 Pro at any range): clusters this close (fraction of the smaller one's larger
  # side) are one object. 0 = plain connectivity.
  merge_gap_ratio: 0.5    # [1]
  # A multirotor's rotor pairs, each a rotor disc thick, lie on arms that put neighbouring hubs
  # 1-2.5 disc diameters apart (a heavier, floppier arm buys nothing): two parallel, congruent
  # elongated clusters whose centres are at most this many band thicknesses apart are one
  # airframe, whatever its size and range. Two drones side by side are far more (1 m at 3 m is
  # ~15 thicknesses of a Mini 3 Pro's pair).
  rotor_band_max_spacing: 3.0   # [band thicknesses]

kalman:
  iou_threshold: 0.1      # [1] minimum IoU of prediction and proposal (1 kHz slices overlap a lot)
  confirm_hits: 3         # [slices] associations to confirm a track
  max_misses: 50          # [slices] a confirmed track survives 50 ms without a proposal
  tentative_max_misses: 2 # [slices]
  # Box centre: white acceleration of PSD q_a. 1e6 px^2/s^3 lets the image velocity change by
  # ~1000 px/s in a second (2 m/s^2 at 3 m is ~1000 px/s^2).
  accel_psd_px2_s3: 1.0e6 # [px^2/s^3]
  size_psd_px2_s: 1.0e4   # [px^2/s] box size random walk (descending: the box grows)
  sigma_centre_px: 2.0    # [px] proposal centre noise (the window's event extent jitters)
  sigma_size_px: 4.0      # [px] proposal width/height noise
  sigma_init_velocity_px_s: 500.0  # [px/s] velocity uncertainty of a new track
  # A ball crossing the drone merges with it into one proposal of several times its area for a
  # few ms (background_severe): a confirmed track takes no proposal whose area differs from its
  # prediction's by more than this factor, and coasts instead. A descending drone's box grows by
  # well under 1 % per slice.
  max_area_ratio: 2.0     # [1]
  # A proposal lying mostly (more than half its area) inside a confirmed track's predicted box is
  # part of the track's object, a rotor disc that fell off its airframe's cluster: the track takes
  # it with its own proposal, if the union passes max_area_ratio.
  absorb_inside_fraction: 0.5   # [1]

radar:
  min_range_m: 0.25       # [m] the driver's: nearer cells are DC and antenna coupling
  max_range_m: 30.0       # [m] beyond the landing approach (paper: below 10 m)
  max_abs_doppler_mps: 40.0   # [m/s] larger |Doppler| is absurd for a landing drone
  range_tolerance_m: 0.15     # [m] |(x, y, z)| must agree with the reported range
  # Scans (200 Hz, slower over UART) serve the event slices within this time of their stamp.
  max_age_ms: 25.0        # [ms]
  # Recent scans searched for the one nearest a slice's stamp. 1 s at 200 Hz: the event stream
  # may arrive later than the radar's (a camera driver or simulator behind real time, another
  # host); a slice is still paired by its stamp with the scan of its time, not the newest one.
  history_scans: 200      # [scans]
  timeout_ms: 200.0       # [ms] no scan for this long: radar silent, events-only tracking

radar_targets:
  # Radar-first acquisition: moving targets in the point cloud alone, for a drone the events show
  # too weakly (night: the photoreceptor cannot follow the blade flicker, so micro-motion and
  # symmetry fail while the box is still right). Derived from the sensor and the airframes:
  # The body's scattering centres (belly, nose, tail, hubs) of airframes up to ~1 m span lie
  # within +-0.45 m of the centre, plus the radar's angle error of a few degrees (~0.15 m at
  # 3 m); the centroid moves under 5 m/s x 5 ms = 2.5 cm per scan. The hubs of larger airframes
  # may start targets of their own: unconfirmed, they end as fragments of the drone's.
  gate_m: 0.6             # [m]
  doppler_alpha: 0.1      # [1] ~10 scans (50 ms) of median Doppler
  # The shipped profile's Doppler resolution is lambda / (2 N_loops N_tx T_chirp) = 3.79 mm /
  # (2 x 16 x 3 x 64 us) = 0.62 m/s (unambiguous to +-4.9 m/s): a slow drone sits in bin 0 with
  # the walls, so every point may start a target and motion is judged from the track.
  # Tolerance: one bin plus the spread of the body's and hubs' radial speeds.
  doppler_tolerance_mps: 1.0  # [m/s]
  # Hovering sways under 0.1 m/s (landing.hover_speed_max_mps 0.2); multirotors land at 0.3-2 m/s
  # and approach at up to ~5 m/s (about where the radial Doppler aliases); a thrown ball moves
  # faster.
  min_speed_mps: 0.2      # [m/s]
  max_speed_mps: 5.0      # [m/s]
  accel_sigma_mps2: 3.0   # [m/s^2] a multirotor's manoeuvres (about 0.3 g)
  sigma_position_m: 0.15  # [m] centroid of a few points of a drone's span
  # A crossing ball stays in the radar's view for well under a second: a landing drone for many.
  confirm_age_s: 0.5      # [s]
  confirm_seen_ratio: 0.5 # [1] the indoor default sees the drone in every scan, far ones less
  max_missed_scans: 40    # [scans] 200 ms at 200 Hz, the radar timeout
  confirm_event_tracks: true
  # Radar acquisition is for light or views in which the events do not show the drone, not for
  # the gaps of a few hundred ms that a crossing ball, an occluder or a split box cause (those the
  # event tracks coast through and GAJO bridges): it waits this long after the events last showed
  # a drone by its cues (the landing selector's 300 ms motion window, three times).
  cue_hold_ms: 1000.0     # [ms]

alignment:
  # Perpendicular gate from the box ray: base + per-metre growth (radar angle noise of ~3 deg is
  # ~5 cm per metre of range).
  perp_base_m: 0.2        # [m]
  perp_per_m: 0.05        # [m/m]
  angle_margin_deg: 5.0   # [deg] beyond the box's angular half-extent
  # Depth gate of a box's points beyond the nearest: this plus the box's metric half-extent
  # (range x tan of its angular half-extent), within which an airframe's points lie at any aspect.
  # This part: the Hann main lobe of a point's range (+-2 bins of 4.2 cm) at either end, and the
  # body and gear below the rotor plane (up to ~0.15 m).
  range_gate_m: 0.25      # [m]
  min_points: 1           # [points] an object cluster needs at least this many
  # The cloud is sparse: a drone missing from a few consecutive scans is still radar-supported.
  # Counted in scans (40 = 200 ms at 200 Hz, the radar timeout): while no scan arrives nothing is
  # lost. The simulated indoor default misses the drone for 50-150 ms now and then.
  support_hold_scans: 40  # [scans]
  # The camera sees the nearest object along a box's ray, the radar also what lies behind a small
  # drone: a radar target in the box's cone nearer than the box's range for this long moves the
  # range to it (the first scans may have found the ceiling before the drone). Twice the time an
  # object crossing the cone spends in it: a 0.25 m cone (box plus angle margin at 2-3 m) crossed
  # at 5 m/s (the fastest a drone lands; a thrown ball is faster) is 50 ms.
  nearer_return_age_s: 0.1  # [s]

micro_motion:
  bin_px: 5               # [px] the paper's 5 x 5 px bins
  # delta i: long enough for 2-3 blade passes per pixel at 100-140 rev/s (2 blades), short
  # enough that the drone moves only a few px (1 m/s at 3 m is 5 px in 10 ms).
  window_us: 10000        # [us] delta i
  # A fully covered bin of a rotor disc: 25 px x 2 events per pass x 2-3 passes = 100-150 events;
  # a ball or bird edge sweeping it once with one polarity gives ~25.
  bin_min_events: 40      # [events]
  on_fraction_min: 0.3    # [1] balanced polarity: ON share within [min, max]
  on_fraction_max: 0.7    # [1]
  min_box_events: 50      # [events] fewer in a box: micro-motion score 0

structure:
  period_us: 5000         # [us] ellipse fitting per track at most every 5 ms (5 slices)
  min_cluster_bins: 3     # [bins] smaller propeller clusters are ignored
  min_axis_px: 4.0        # [px] ellipses with a shorter minor axis are ignored
  mirror_sigma: 0.25      # [1] mirror error / mean hub distance scoring e^-1
  radius_sigma: 0.25      # [1] coefficient of variation of hub distances scoring e^-1
  rotor_counts: [4, 6]    # [rotors] quad-X and hexacopter layouts
  # Front and rear discs overlap in the image on stacked-arm airframes (Mini 3 Pro): two mirrored
  # clusters count as a four/six-rotor drone.
  accept_merged_pairs: true

classifier:
  evidence_alpha: 0.2     # [1] running average weight of each new micro-motion/symmetry score
  micro_motion_min: 0.3   # [0..1] running micro-motion score of a drone
  symmetry_min: 0.4       # [0..1] running symmetry score of a drone
  release_ratio: 0.7      # [1] a drone stays one until its micro-motion drops below 0.7 x its minimum
  # A drone's rotor layout does not change, only how well a 10 ms window shows it (front and rear
  # discs overlapping, the drone near the image edge or half occluded: running symmetry 0.1-0.3
  # for hundreds of ms on the simulated indoor default), while the spinning rotors keep their
  # micro-motion. 0 = once its structure has been seen, a drone stays one on micro-motion and
  # radar support alone.
  symmetry_release_ratio: 0.0  # [1]
  require_radar: true     # a drone needs radar support unless the radar is silent

landing:
  motion_window_ms: 300.0     # [ms] range rate and image speed fitted over this history
  motion_min_span_ms: 60.0    # [ms] less history: motion unknown
  # Hovering drones sway by a few cm at periods of seconds (< 0.1 m/s); a landing drone descends
  # or manoeuvres at 0.3-2 m/s.
  hover_speed_max_mps: 0.2    # [m/s]
  descent_rate_min_mps: 0.15  # [m/s]
  # [slices] a better landing candidate must win this long in a row: one motion window, so that
  # its better class rests on a whole fit, not on the excursion of a fit that shares most samples.
  switch_slices: 300
  nominal_range_m: 4.0        # [m] range for image speeds before any radar range

input:
  # EVT 3.0 readout steps back by ~11 us now and then; such events are processed at the newest
  # time. Larger steps back are skipped and counted.
  reorder_tolerance_us: 100   # [us]
  slice_tolerance_us: 1000    # [us] events later than the slice end + this are skipped
  clock_reset_ms: 1000.0      # [ms] time jumping back further restarts the tracker
  event_timeout_ms: 50.0      # [ms] no event slice for this long: radar-only tracking
  # [ms] over DDS the event slices lag the radar scans (tens of ms on a loaded pad computer, up to
  # 1.6 s with the simulated camera behind real time): the node holds a scan until the slice of its
  # time has been taken, or no packet arrived for event_timeout_ms (events stopped: radar-only at
  # once), at most this long, so that CCT sees both in time order.
  radar_hold_ms: 2000.0
  radar_only_gate_m: 0.5      # [m] radar-only: points this near the predicted drone position
