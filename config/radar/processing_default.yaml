# Host-side FMCW chain of the radar driver (services/radar-driver/README.md), tuned for the
# 200 Hz IWR1843 profile iwr1843_200hz.cfg: 256 samples x 16 loops x 12 virtual antennas.
version: 1
range_window: hann            # hann | blackman | rectangular
doppler_window: hann          # hann | blackman | rectangular
range_fft_size: 0             # [bins] 0: ADC samples rounded up to a power of two (256)
doppler_fft_size: 0           # [bins] 0: loops rounded up to a power of two (16)
azimuth_fft_size: 64          # [bins] 8 azimuth elements zero-padded 8x
static_clutter_removal: true  # subtract the per-frame mean of every range bin and antenna
range_cfar:
  guard_cells: 2              # [bins] each side (the Hann main lobe is +-2 bins)
  training_cells: 8           # [bins] each side
  threshold_db: 15.0          # [dB] above the cell-averaged noise
  mode: caso                  # ca | caso | cago: smaller-of, so a target 3 bins off does not mask
doppler_cfar:
  guard_cells: 1              # [bins] each side
  training_cells: 4           # [bins] each side: 2 x (1 + 4) + 1 = 11 of the 16 Doppler bins
  threshold_db: 10.0          # [dB]
  mode: ca                    # ca | caso | cago
peak_grouping: true           # keep only local maxima of the range-Doppler map
min_range_m: 0.25             # [m] skip DC and antenna coupling
max_range_m: 0.0              # [m] 0: the chirp's max range (10.7 m)
max_points: 64                # strongest kept per frame
fft_planning: measure         # measure | estimate (FFTW planner effort, at start-up only)
