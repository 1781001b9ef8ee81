#include "mmeloc/event_driver/sim_rain.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sim_random.hpp"

namespace mmeloc::event_driver::sim {
namespace {

constexpr double kN0 = 8000.0;  // [m^-3 mm^-1] Marshall-Palmer intercept
constexpr double kMinDiameterMm = 0.5, kMaxDiameterMm = 5.0, kBinMm = 0.05;
constexpr int kMaxEventsPerCrossing = 4;

double lambda_per_mm(double rate_mm_per_h) { return 4.1 * std::pow(rate_mm_per_h, -0.21); }
double fall_speed_mps(double diameter_mm) { return 3.78 * std::pow(diameter_mm, 0.67); }

}  // namespace

RainModel::RainModel(const scenario::Rain& rain, const geometry::CameraIntrinsics& camera,
                     double drop_contrast, double contrast_threshold, std::uint64_t key,
                     double min_distance_m)
    : cam_(camera),
      contrast_(drop_contrast),
      threshold_(contrast_threshold),
      min_z_(min_distance_m),
      key_(key) {
  if (!(rain.rate_mm_per_h > 0.0)) throw std::invalid_argument("rain: rate_mm_per_h must be > 0");
  if (!(drop_contrast > 0.0 && drop_contrast <= 1.0)) {
    throw std::invalid_argument("rain: drop contrast must be in (0, 1]");
  }
  if (!(contrast_threshold > 0.0)) throw std::invalid_argument("rain: contrast threshold <= 0");
  if (!(camera.fx > 0.0 && camera.fy > 0.0 && camera.width > 0 && camera.height > 0)) {
    throw std::invalid_argument("rain: bad camera intrinsics");
  }
  // A drop fires once its darkening of one pixel crosses the threshold: fill c = 1 - e^-theta.
  fill_min_ = (1.0 - std::exp(-threshold_)) / contrast_;
  if (fill_min_ > 1.0) return;  // too faint ever to fire: no drops
  const double lambda = lambda_per_mm(rain.rate_mm_per_h);
  const double sx = camera.width / camera.fx, sy = camera.height / camera.fy;  // [m/m] section
  double total = 0.0;
  for (double d = kMinDiameterMm + 0.5 * kBinMm; d < kMaxDiameterMm; d += kBinMm) {
    const double z = visible_from_m(d);
    const double flux = kN0 * std::exp(-lambda * d) * kBinMm * fall_speed_mps(d) * (z * sx) * (z * sy);
    total += flux;
    diameter_.push_back(d);
    cdf_.push_back(total);
  }
  rate_per_s_ = total;
  for (double& c : cdf_) c /= total;
}

double RainModel::visible_from_m(double diameter_mm) const {
  if (fill_min_ > 1.0) return 0.0;
  const double d_px = std::sqrt(4.0 * fill_min_ / std::numbers::pi);  // image diameter at z_vis
  return 0.5 * (cam_.fx + cam_.fy) * 1e-3 * diameter_mm / d_px;
}

int RainModel::events_per_crossing(double z_m, double diameter_m) const {
  const double d_px = 0.5 * (cam_.fx + cam_.fy) * diameter_m / z_m;
  const double fill = std::min(1.0, 0.25 * std::numbers::pi * d_px * d_px);
  const double step = -std::log(std::max(1e-6, 1.0 - fill * contrast_));
  return std::min(kMaxEventsPerCrossing, static_cast<int>(step / threshold_ + 1e-9));
}

bool RainModel::advance(Drop& d, double from_us, double to_us, std::vector<RainEvent>& out) const {
  const double end_us = std::max(from_us, to_us);
  double t = std::max(from_us, d.t0_us);
  auto emit = [&](double t_us, int x, int y, std::uint8_t p, int n) {
    for (int k = 0; k < n; ++k) {
      out.push_back({static_cast<std::int64_t>(std::floor(t_us)), static_cast<std::uint16_t>(x),
                     static_cast<std::uint16_t>(y), p});
    }
  };
  while (t <= end_us) {
    const double z = d.z0 - d.v * 1e-6 * (t - d.t0_us);
    const double u = z > 0.0 ? cam_.fx * d.X / z + cam_.cx : -1.0;
    const double w = z > 0.0 ? cam_.fy * d.Y / z + cam_.cy : -1.0;
    const bool gone = z < min_z_ || u < 0.0 || w < 0.0 || u >= cam_.width || w >= cam_.height;
    const int px = gone ? -1 : static_cast<int>(u), py = gone ? -1 : static_cast<int>(w);
    if (px != d.px || py != d.py) {
      if (d.px >= 0) emit(t, d.px, d.py, 1, d.n);  // the pixel it leaves brightens again
      if (gone) return false;
      d.px = px;
      d.py = py;
      d.n = events_per_crossing(z, d.diameter_m);
      emit(t, px, py, 0, d.n);
    }
    // Next sample half a pixel on: the image moves radially at r v / z [px/s].
    const double r = std::hypot(u - cam_.cx, w - cam_.cy);
    const double speed = std::max(1.0, (r + 1.0) * d.v / z);  // [px/s]
    t += std::clamp(0.5e6 / speed, 1.0, 1000.0);  // and at least every ms (its size grows)
  }
  return true;
}

void RainModel::step(double ta_us, double tb_us, std::vector<RainEvent>& out) {
  if (rate_per_s_ <= 0.0 || !(tb_us > ta_us)) return;
  // Births in (ta, tb]: a Poisson process, its generator keyed by the step.
  const auto step_index = static_cast<std::uint64_t>(std::llround(ta_us));
  detail::Rng rng(detail::hash_key(key_, step_index));
  const double rate_per_us = rate_per_s_ * 1e-6;
  const double sx = cam_.width / cam_.fx, sy = cam_.height / cam_.fy;
  for (double t = ta_us + rng.exponential() / rate_per_us; t <= tb_us;
       t += rng.exponential() / rate_per_us) {
    const double q = rng.uniform();
    const std::size_t bin =
        std::min<std::size_t>(static_cast<std::size_t>(std::lower_bound(cdf_.begin(), cdf_.end(), q) -
                                                       cdf_.begin()),
                              cdf_.size() - 1);
    const double d_mm = diameter_[bin] + kBinMm * (rng.uniform() - 0.5);
    const double z = visible_from_m(d_mm);
    Drop drop{};
    drop.t0_us = t;
    drop.z0 = z;
    drop.X = z * sx * (rng.uniform() - cam_.cx / cam_.width);
    drop.Y = z * sy * (rng.uniform() - cam_.cy / cam_.height);
    drop.v = fall_speed_mps(d_mm);
    drop.diameter_m = 1e-3 * d_mm;
    drops_.push_back(drop);
  }
  std::erase_if(drops_, [&](Drop& d) { return !advance(d, ta_us, tb_us, out); });
}

}  // namespace mmeloc::event_driver::sim
