#include "mmeloc/optimizer/params.hpp"

#include "mmeloc/config/reader.hpp"

namespace mmeloc::optimizer {

Params parse_params(const config::Reader& r) {
  Params p;

  const auto f = r.section("factors");
  p.factors.sigma_event_px = f.required<double>("sigma_event_px", {1e-3, 100.0}, "px");
  p.factors.sigma_range_m = f.required<double>("sigma_range_m", {1e-4, 10.0}, "m");
  p.factors.sigma_direction_rad = f.required<double>("sigma_direction_rad", {1e-5, 1.0}, "rad");
  p.factors.sigma_translation_m = f.required<double>("sigma_translation_m", {1e-4, 10.0}, "m");
  p.factors.accel_psd = f.required<double>("accel_psd", {1e-6, 1e6}, "m^2/s^3");
  p.factors.initial_speed_sigma_mps =
      f.required<double>("initial_speed_sigma_mps", {1e-3, 100.0}, "m/s");

  const auto rb = r.section("robust");
  p.robust.kind =
      rb.choice("loss", {"huber", "cauchy"}) == "huber" ? LossKind::Huber : LossKind::Cauchy;
  p.robust.scale = rb.required<double>("scale", {0.1, 100.0}, "sigma");

  const auto st = r.section("short_term");
  p.short_term.max_iterations = st.required<int>("max_iterations", {1, 50});
  p.short_term.step_tolerance_m = st.required<double>("step_tolerance_m", {0.0, 1e-2}, "m");

  const auto w = r.section("window");
  p.window.size = w.required<int>("size", {3, 200}, "variables");
  p.window.adaptive = w.required<bool>("adaptive");
  p.window.motion_threshold_m = w.required<double>("motion_threshold_m", {1e-6, 10.0}, "m");
  p.window.relinearise_threshold_m = w.required<double>("relinearise_threshold_m", {0.0, 1.0}, "m");
  p.window.relinearise_weight_tolerance =
      w.required<double>("relinearise_weight_tolerance", {0.0, 1.0});
  p.window.max_relinearisations = w.required<int>("max_relinearisations", {0, 20});
  p.window.max_factor_span = w.required<int>("max_factor_span", {2, 64}, "variables");

  const auto imu = r.section("imu");
  p.imu.timeout_s = imu.required<double>("timeout_s", {1e-4, 10.0}, "s");
  p.imu.buffer_s = imu.required<double>("buffer_s", {0.1, 60.0}, "s");
  p.imu.velocity_baseline_s = imu.required<double>("velocity_baseline_s", {1e-3, 5.0}, "s");

  const auto m = r.section("modalities");
  p.modalities.event_timeout_s = m.required<double>("event_timeout_s", {1e-4, 60.0}, "s");
  p.modalities.radar_timeout_s = m.required<double>("radar_timeout_s", {1e-4, 60.0}, "s");
  p.modalities.lost_timeout_s = m.required<double>("lost_timeout_s", {1e-3, 600.0}, "s");
  p.modalities.radar_max_age_s = m.required<double>("radar_max_age_s", {0.0, 10.0}, "s");
  if (p.modalities.lost_timeout_s <= p.modalities.event_timeout_s ||
      p.modalities.lost_timeout_s <= p.modalities.radar_timeout_s) {
    m.fail("lost_timeout_s", "must be longer than event_timeout_s and radar_timeout_s");
  }
  const auto o = r.section("output");
  p.output.predict_after_s = o.required<double>("predict_after_s", {1e-3, 10.0}, "s");
  p.output.predict_rate_hz = o.required<double>("predict_rate_hz", {1.0, 10000.0}, "Hz");
  if (p.output.predict_after_s >= p.modalities.lost_timeout_s) {
    o.fail("predict_after_s", "must be shorter than modalities.lost_timeout_s");
  }
  if (p.imu.buffer_s < p.imu.velocity_baseline_s) {
    imu.fail("buffer_s", "must be at least velocity_baseline_s");
  }
  return p;
}

Params load_params(const std::string& file) {
  return config::load<Params>(file, kParamsVersion, parse_params);
}

}  // namespace mmeloc::optimizer
