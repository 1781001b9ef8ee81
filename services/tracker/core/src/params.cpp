#include "mmeloc/tracker/params.hpp"

#include "mmeloc/config/reader.hpp"

namespace mmeloc::tracker {

Params parse_params(const config::Reader& r) {
  Params p;

  const auto sae = r.section("sae");
  p.sae.T_k_us = sae.required<std::int64_t>("T_k_us", {0, 1'000'000}, "us");
  p.sae.T_n_us = sae.required<std::int64_t>("T_n_us", {1, 1'000'000}, "us");

  const auto g = r.section("grid");
  p.grid.c_w_px = g.required<int>("c_w_px", {2, 256}, "px");
  p.grid.c_h_px = g.required<int>("c_h_px", {2, 256}, "px");
  p.grid.c_thres_events = g.required<int>("c_thres_events", {0, 1'000'000}, "events");
  p.grid.c_dt_us = g.required<std::int64_t>("c_dt_us", {100, 1'000'000}, "us");
  p.grid.link_radius_cells = g.required<int>("link_radius_cells", {1, 8}, "cells");
  p.grid.merge_gap_ratio = g.required<double>("merge_gap_ratio", {0.0, 5.0});
  p.grid.rotor_band_max_spacing =
      g.required<double>("rotor_band_max_spacing", {0.0, 10.0}, "band thicknesses");

  const auto k = r.section("kalman");
  p.kalman.iou_threshold = k.required<double>("iou_threshold", {0.0, 1.0});
  p.kalman.confirm_hits = k.required<int>("confirm_hits", {1, 1000}, "slices");
  p.kalman.max_misses = k.required<int>("max_misses", {0, 100'000}, "slices");
  p.kalman.tentative_max_misses = k.required<int>("tentative_max_misses", {0, 1000}, "slices");
  p.kalman.accel_psd_px2_s3 = k.required<double>("accel_psd_px2_s3", {0.0, 1e12}, "px^2/s^3");
  p.kalman.size_psd_px2_s = k.required<double>("size_psd_px2_s", {0.0, 1e9}, "px^2/s");
  p.kalman.sigma_centre_px = k.required<double>("sigma_centre_px", {1e-3, 1000.0}, "px");
  p.kalman.sigma_size_px = k.required<double>("sigma_size_px", {1e-3, 1000.0}, "px");
  p.kalman.sigma_init_velocity_px_s =
      k.required<double>("sigma_init_velocity_px_s", {1e-3, 1e6}, "px/s");
  p.kalman.max_area_ratio = k.required<double>("max_area_ratio", {1.0, 1e6});
  p.kalman.absorb_inside_fraction = k.required<double>("absorb_inside_fraction", {0.0, 1.0});

  const auto rd = r.section("radar");
  p.radar.min_range_m = rd.required<double>("min_range_m", {0.0, 100.0}, "m");
  p.radar.max_range_m = rd.required<double>("max_range_m", {0.1, 1000.0}, "m");
  p.radar.max_abs_doppler_mps = rd.required<double>("max_abs_doppler_mps", {0.1, 1000.0}, "m/s");
  p.radar.range_tolerance_m = rd.required<double>("range_tolerance_m", {1e-4, 10.0}, "m");
  p.radar.max_age_ms = rd.required<double>("max_age_ms", {0.0, 10'000.0}, "ms");
  p.radar.history_scans = rd.required<int>("history_scans", {1, 1000}, "scans");
  p.radar.timeout_ms = rd.required<double>("timeout_ms", {1.0, 60'000.0}, "ms");
  if (p.radar.max_range_m <= p.radar.min_range_m) {
    rd.fail("max_range_m", "must be greater than min_range_m");
  }

  const auto rt = r.section("radar_targets");
  p.radar_targets.gate_m = rt.required<double>("gate_m", {0.01, 10.0}, "m");
  p.radar_targets.doppler_alpha = rt.required<double>("doppler_alpha", {1e-4, 1.0});
  p.radar_targets.doppler_tolerance_mps =
      rt.required<double>("doppler_tolerance_mps", {0.0, 100.0}, "m/s");
  p.radar_targets.min_speed_mps = rt.required<double>("min_speed_mps", {0.0, 100.0}, "m/s");
  p.radar_targets.max_speed_mps = rt.required<double>("max_speed_mps", {0.1, 100.0}, "m/s");
  if (p.radar_targets.max_speed_mps <= p.radar_targets.min_speed_mps) {
    rt.fail("max_speed_mps", "must be greater than min_speed_mps");
  }
  p.radar_targets.accel_sigma_mps2 =
      rt.required<double>("accel_sigma_mps2", {1e-3, 1000.0}, "m/s^2");
  p.radar_targets.sigma_position_m = rt.required<double>("sigma_position_m", {1e-3, 10.0}, "m");
  p.radar_targets.confirm_age_s = rt.required<double>("confirm_age_s", {0.01, 60.0}, "s");
  p.radar_targets.confirm_seen_ratio = rt.required<double>("confirm_seen_ratio", {0.0, 1.0});
  p.radar_targets.max_missed_scans = rt.required<int>("max_missed_scans", {0, 100'000}, "scans");
  p.radar_targets.confirm_event_tracks = rt.required<bool>("confirm_event_tracks");
  p.radar_targets.cue_hold_ms = rt.required<double>("cue_hold_ms", {0.0, 600'000.0}, "ms");

  const auto a = r.section("alignment");
  p.alignment.perp_base_m = a.required<double>("perp_base_m", {0.0, 10.0}, "m");
  p.alignment.perp_per_m = a.required<double>("perp_per_m", {0.0, 1.0}, "m/m");
  p.alignment.angle_margin_deg = a.required<double>("angle_margin_deg", {0.0, 90.0}, "deg");
  p.alignment.range_gate_m = a.required<double>("range_gate_m", {0.0, 100.0}, "m");
  p.alignment.min_points = a.required<int>("min_points", {1, 1000}, "points");
  p.alignment.support_hold_scans = a.required<int>("support_hold_scans", {0, 100'000}, "scans");
  p.alignment.nearer_return_age_s = a.required<double>("nearer_return_age_s", {0.0, 60.0}, "s");
  if (p.alignment.perp_base_m <= 0.0 && p.alignment.perp_per_m <= 0.0) {
    a.fail("perp_base_m", "perp_base_m and perp_per_m cannot both be 0 (no point could align)");
  }

  const auto mm = r.section("micro_motion");
  p.micro_motion.bin_px = mm.required<int>("bin_px", {1, 64}, "px");
  p.micro_motion.window_us = mm.required<std::int64_t>("window_us", {100, 1'000'000}, "us");
  p.micro_motion.bin_min_events = mm.required<int>("bin_min_events", {1, 1'000'000}, "events");
  p.micro_motion.on_fraction_min = mm.required<double>("on_fraction_min", {0.0, 1.0});
  p.micro_motion.on_fraction_max = mm.required<double>("on_fraction_max", {0.0, 1.0});
  p.micro_motion.min_box_events = mm.required<int>("min_box_events", {1, 10'000'000}, "events");
  if (p.micro_motion.on_fraction_max < p.micro_motion.on_fraction_min) {
    mm.fail("on_fraction_max", "must be at least on_fraction_min");
  }

  const auto st = r.section("structure");
  p.structure.period_us = st.required<std::int64_t>("period_us", {0, 10'000'000}, "us");
  p.structure.min_cluster_bins = st.required<int>("min_cluster_bins", {1, 100'000}, "bins");
  p.structure.min_axis_px = st.required<double>("min_axis_px", {0.0, 1000.0}, "px");
  p.structure.mirror_sigma = st.required<double>("mirror_sigma", {1e-3, 10.0});
  p.structure.radius_sigma = st.required<double>("radius_sigma", {1e-3, 10.0});
  p.structure.rotor_counts = st.sequence<int>("rotor_counts", 0, {2, 16}, "rotors");
  if (p.structure.rotor_counts.empty()) st.fail("rotor_counts", "needs at least one layout");
  p.structure.accept_merged_pairs = st.required<bool>("accept_merged_pairs");

  const auto c = r.section("classifier");
  p.classifier.evidence_alpha = c.required<double>("evidence_alpha", {1e-4, 1.0});
  p.classifier.micro_motion_min = c.required<double>("micro_motion_min", {0.0, 1.0});
  p.classifier.symmetry_min = c.required<double>("symmetry_min", {0.0, 1.0});
  p.classifier.release_ratio = c.required<double>("release_ratio", {0.0, 1.0});
  p.classifier.symmetry_release_ratio = c.required<double>("symmetry_release_ratio", {0.0, 1.0});
  p.classifier.require_radar = c.required<bool>("require_radar");

  const auto l = r.section("landing");
  p.landing.motion_window_ms = l.required<double>("motion_window_ms", {1.0, 60'000.0}, "ms");
  p.landing.motion_min_span_ms = l.required<double>("motion_min_span_ms", {0.0, 60'000.0}, "ms");
  p.landing.hover_speed_max_mps = l.required<double>("hover_speed_max_mps", {0.0, 100.0}, "m/s");
  p.landing.descent_rate_min_mps = l.required<double>("descent_rate_min_mps", {0.0, 100.0}, "m/s");
  p.landing.switch_slices = l.required<int>("switch_slices", {1, 1'000'000}, "slices");
  p.landing.nominal_range_m = l.required<double>("nominal_range_m", {0.1, 1000.0}, "m");
  if (p.landing.motion_min_span_ms > p.landing.motion_window_ms) {
    l.fail("motion_min_span_ms", "must not exceed motion_window_ms");
  }

  const auto in = r.section("input");
  p.input.reorder_tolerance_us =
      in.required<std::int64_t>("reorder_tolerance_us", {0, 1'000'000}, "us");
  p.input.slice_tolerance_us =
      in.required<std::int64_t>("slice_tolerance_us", {0, 1'000'000}, "us");
  p.input.clock_reset_ms = in.required<double>("clock_reset_ms", {1.0, 1e7}, "ms");
  p.input.event_timeout_ms = in.required<double>("event_timeout_ms", {0.1, 60'000.0}, "ms");
  p.input.radar_only_gate_m = in.required<double>("radar_only_gate_m", {0.01, 100.0}, "m");
  p.input.radar_hold_ms =
      in.optional<double>("radar_hold_ms", p.input.radar_hold_ms, {0.0, 10'000.0});
  if (p.input.clock_reset_ms * 1000.0 <= static_cast<double>(p.input.reorder_tolerance_us)) {
    in.fail("clock_reset_ms", "must be longer than reorder_tolerance_us");
  }
  return p;
}

Params load_params(const std::string& file) {
  return config::load<Params>(file, kParamsVersion, parse_params);
}

}  // namespace mmeloc::tracker
