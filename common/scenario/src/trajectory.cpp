#include "mmeloc/scenario/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace mmeloc::scenario {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Overshoot of a unit-speed reversal per second of reversal: 1/2 - 2 I(1/2).
double overshoot_per_turn_second() { return SmoothWave::turn_overshoot(1.0, 1.0); }

// Mean of |v_xy| over [0, T] by composite Simpson with n (even) intervals.
double mean_horizontal_speed(const std::function<Eigen::Vector2d(double)>& v_xy, double T, int n) {
  n += n % 2;
  const double h = T / n;
  double sum = 0.0;
  for (int i = 0; i <= n; ++i) {
    const double w = (i == 0 || i == n) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
    sum += w * v_xy(i * h).norm();
  }
  return sum * h / 3.0 / T;
}

}  // namespace

double speed_band_target(SpeedBand band) {
  switch (band) {
    case SpeedBand::kSlow:
      return 0.3;
    case SpeedBand::kMedium:
      return 0.75;
    case SpeedBand::kRapid:
      return 1.25;
  }
  return 0.75;
}

std::pair<double, double> speed_band_limits(SpeedBand band) {
  switch (band) {
    case SpeedBand::kSlow:
      return {0.0, 0.5};
    case SpeedBand::kMedium:
      return {0.5, 1.0};
    case SpeedBand::kRapid:
      return {1.0, 1.5};
  }
  return {0.5, 1.0};
}

std::string_view to_string(SpeedBand band) {
  switch (band) {
    case SpeedBand::kSlow:
      return "slow";
    case SpeedBand::kMedium:
      return "medium";
    case SpeedBand::kRapid:
      return "rapid";
  }
  return "?";
}

// Yaw policy on top of the path. Heading: psi = atan2(v_y, v_x), and by the quotient rule
// psi' = (v_x a_y - v_y a_x) / (v_x^2 + v_y^2).
TrajectorySample Trajectory::at(double t_s) const {
  TrajectorySample s;
  static_cast<PathSample&>(s) = path(t_s);
  switch (yaw_.mode) {
    case YawMode::kFixed:
      s.yaw_rad = yaw_.initial_rad;
      s.yaw_rate_rad_per_s = 0.0;
      break;
    case YawMode::kConstantRate:
      s.yaw_rad = std::remainder(yaw_.initial_rad + yaw_.rate_rad_per_s * t_s, kTwoPi);
      s.yaw_rate_rad_per_s = yaw_.rate_rad_per_s;
      break;
    case YawMode::kHeading: {
      const double vx = s.v_W.x(), vy = s.v_W.y();
      const double v2 = vx * vx + vy * vy;
      if (v2 > 0.0) {
        s.yaw_rad = std::atan2(vy, vx);
        s.yaw_rate_rad_per_s = (vx * s.a_W.y() - vy * s.a_W.x()) / v2;
      } else {
        s.yaw_rad = yaw_.initial_rad;
        s.yaw_rate_rad_per_s = 0.0;
      }
      break;
    }
  }
  return s;
}

// ---------------------------------------------------------------------------------------------

namespace {
// Zigzag unit-rate shape (x legs at speed 1). Half-periods: x: D_x / 1, y: D_y / r_y with
// D = 2 (A - e) + e / c the distance-equivalent of a half period (c = overshoot per reversal
// second); one y half-period spans legs_per_sweep x half-periods.
double half_period_distance(double amplitude_m, double overshoot_m) {
  return 2.0 * (amplitude_m - overshoot_m) + overshoot_m / overshoot_per_turn_second();
}
double zigzag_y_overshoot(const ZigzagConfig& c) {
  return std::min(c.turn_overshoot_m, 0.25 * c.area_m.y());
}
double zigzag_y_ratio(const ZigzagConfig& c) {
  if (c.legs_per_sweep < 1) throw std::invalid_argument("zigzag: legs_per_sweep must be >= 1");
  return half_period_distance(0.5 * c.area_m.y(), zigzag_y_overshoot(c)) /
         (c.legs_per_sweep * half_period_distance(0.5 * c.area_m.x(), c.turn_overshoot_m));
}
SmoothWave zigzag_x_wave(const ZigzagConfig& c) {
  const double e = c.turn_overshoot_m;
  if (!(e > 0.0) || !(e < 0.5 * c.area_m.x())) {
    throw std::invalid_argument("zigzag: the turn overshoot must be in (0, area_x / 2)");
  }
  return SmoothWave::triangle(0.5 * c.area_m.x(), 1.0, e / overshoot_per_turn_second());
}
SmoothWave zigzag_y_wave(const ZigzagConfig& c) {
  const double r_y = zigzag_y_ratio(c);
  return SmoothWave::triangle(0.5 * c.area_m.y(), r_y,
                              zigzag_y_overshoot(c) / (overshoot_per_turn_second() * r_y));
}
}  // namespace

ZigzagTrajectory::ZigzagTrajectory(const ZigzagConfig& c, YawConfig yaw, double duration_s)
    : Trajectory(yaw),
      c_(c),
      x_(zigzag_x_wave(c)),
      y_(zigzag_y_wave(c)),
      r_y_(zigzag_y_ratio(c)),
      e_y_(zigzag_y_overshoot(c)) {
  const double ce = overshoot_per_turn_second();
  const double wx = c.turn_overshoot_m / ce;  // unit-rate reversal durations
  const double wy = e_y_ / (ce * r_y_);
  sigma0_x_ = 0.5 * c.area_m.x() - c.turn_overshoot_m;  // from -(A_x - e) up to the centre
  sigma0_y_ = y_.period_s() - 0.5 * wy;  // middle of the lower reversal: y = -A_y, v_y = 0

  // Time scale: mean horizontal speed = Lambda(lambda T) / T with Lambda the arc length of the
  // unit shape; integrate Lambda until it reaches target * T.
  if (!(duration_s > 0.0) || !(c.mean_speed_mps > 0.0)) {
    throw std::invalid_argument("zigzag: duration and mean speed must be positive");
  }
  const double target = c.mean_speed_mps * duration_s;
  const double ds = std::min(wx, wy) / 64.0;
  auto speed = [&](double sigma) {
    return std::hypot(x_.at(sigma + sigma0_x_).v, y_.at(sigma + sigma0_y_).v);
  };
  double s = 0.0, arc = 0.0, f0 = speed(0.0);
  while (true) {
    const double fm = speed(s + 0.5 * ds), f1 = speed(s + ds);
    const double step = ds / 6.0 * (f0 + 4.0 * fm + f1);
    if (arc + step >= target) {
      // Inside the last step the speed is smooth; one Newton step from its start suffices.
      s += (target - arc) / std::max(f0, 1e-12);
      break;
    }
    arc += step;
    s += ds;
    f0 = f1;
  }
  lambda_ = s / duration_s;
}

PathSample ZigzagTrajectory::path(double t_s) const {
  const double sigma = lambda_ * t_s;
  const WaveSample x = x_.at(sigma + sigma0_x_);
  const WaveSample y = y_.at(sigma + sigma0_y_);
  const double l = lambda_, l2 = l * l, l3 = l2 * l;
  const double z_mid = 0.5 * (c_.altitude_min_m + c_.altitude_max_m);
  const double dz = 0.5 * (c_.altitude_max_m - c_.altitude_min_m);
  const double wz = kTwoPi / c_.altitude_period_s;
  const double sz = std::sin(wz * t_s), cz = std::cos(wz * t_s);
  PathSample p;
  p.p_W = {c_.center_m.x() + x.x, c_.center_m.y() + y.x, z_mid + dz * sz};
  p.v_W = {l * x.v, l * y.v, dz * wz * cz};
  p.a_W = {l2 * x.a, l2 * y.a, -dz * wz * wz * sz};
  p.j_W = {l3 * x.j, l3 * y.j, -dz * wz * wz * wz * cz};
  return p;
}

// ---------------------------------------------------------------------------------------------

namespace {
// Unit square loop, x component from the middle of the +x side (x = 1, moving +y): hold, blend
// to -1 (top side, moving -x), hold, blend to 0 (left side), hold, blend to +1 (bottom side),
// hold, blend to 0. Side length Ls + w = 2.
SmoothWave unit_square_x(double corner_fraction) {
  if (!(corner_fraction > 0.0) || !(corner_fraction < 1.0)) {
    throw std::invalid_argument("square_spiral: corner_fraction must be in (0, 1)");
  }
  const double w = 2.0 * corner_fraction;
  const double ls = 2.0 - w;
  return SmoothWave({{0.5 * ls, 0.0, 0.0},
                     {w, 0.0, -1.0},
                     {ls, -1.0, -1.0},
                     {w, -1.0, 0.0},
                     {ls, 0.0, 0.0},
                     {w, 0.0, 1.0},
                     {ls, 1.0, 1.0},
                     {w, 1.0, 0.0},
                     {0.5 * ls, 0.0, 0.0}},
                    1.0);
}
}  // namespace

SquareSpiralTrajectory::SquareSpiralTrajectory(const SquareSpiralConfig& c, YawConfig yaw,
                                               double duration_s)
    : Trajectory(yaw), c_(c), q_(unit_square_x(c.corner_fraction)), duration_(duration_s) {
  if (!(c.start_half_side_m > 0.0) || !(c.end_half_side_m > 0.0) || !(duration_s > 0.0)) {
    throw std::invalid_argument("square_spiral: half-sides and duration must be positive");
  }
  const double target = c.mean_speed_mps;
  // f(V) = mean horizontal speed over [0, T]; it grows with V (bisection).
  const double h_min = std::min(c.start_half_side_m, c.end_half_side_m);
  auto mean_speed = [&](double v) {
    speed_ = v;
    const double loops = v * duration_s / (h_min * q_.period_s());
    const int n = std::max(2000, static_cast<int>(400.0 * loops));
    return mean_horizontal_speed(
        [this](double t) { return Eigen::Vector2d(path(t).v_W.head<2>()); }, duration_s, n);
  };
  if (mean_speed(0.0) >= target) {
    throw std::invalid_argument(
        "square_spiral: the change of half-side alone is faster than the mean speed");
  }
  double lo = 0.0, hi = 2.0 * target;
  while (mean_speed(hi) < target) hi *= 2.0;
  for (int i = 0; i < 50 && (hi - lo) > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (mean_speed(mid) < target ? lo : hi) = mid;
  }
  speed_ = 0.5 * (lo + hi);
}

WaveSample SquareSpiralTrajectory::qx(double sigma) const { return q_.at(sigma); }

WaveSample SquareSpiralTrajectory::qy(double sigma) const {
  WaveSample s = q_.at(sigma + 0.25 * q_.period_s());
  return {-s.x, -s.v, -s.a, -s.j};
}

double SquareSpiralTrajectory::sigma(double t_s) const {
  const double T = duration_, h0 = c_.start_half_side_m, h1 = c_.end_half_side_m;
  const double V = speed_;
  if (t_s <= 0.0) return V * t_s / h0;
  const double k = (h1 - h0) / T;
  const double tc = std::min(t_s, T);
  // (V / k) ln(1 + k t / h0), written with log1p; V t / h0 in the limit k -> 0.
  const double x = k * tc / h0;
  const double s = std::abs(x) < 1e-12 ? V * tc / h0 : V / k * std::log1p(x);
  return s + V * (t_s - tc) / h1;
}

PathSample SquareSpiralTrajectory::path(double t_s) const {
  const double T = duration_;
  const bool inside = t_s >= 0.0 && t_s <= T;
  const double k = inside ? (c_.end_half_side_m - c_.start_half_side_m) / T : 0.0;  // h'
  const double h = t_s <= 0.0 ? c_.start_half_side_m
                   : t_s >= T ? c_.end_half_side_m
                              : c_.start_half_side_m + k * t_s;
  const double V = speed_;
  const double ds = V / h;              // sigma'
  const double dds = -V * k / (h * h);  // sigma''
  const double sig = sigma(t_s);
  const WaveSample qxs = qx(sig), qys = qy(sig);
  const double dzt = c_.end_altitude_m - c_.start_altitude_m;
  const double u = t_s / T;
  PathSample p;
  p.p_W = {c_.center_m.x() + h * qxs.x, c_.center_m.y() + h * qys.x,
           c_.start_altitude_m + dzt * Septic::s(u)};
  p.v_W = {k * qxs.x + V * qxs.v, k * qys.x + V * qys.v, dzt * Septic::ds(u) / T};
  p.a_W = {ds * (k * qxs.v + V * qxs.a), ds * (k * qys.v + V * qys.a),
           dzt * Septic::dds(u) / (T * T)};
  p.j_W = {dds * (k * qxs.v + V * qxs.a) + ds * ds * (k * qxs.a + V * qxs.j),
           dds * (k * qys.v + V * qys.a) + ds * ds * (k * qys.a + V * qys.j),
           dzt * Septic::ddds(u) / (T * T * T)};
  return p;
}

// ---------------------------------------------------------------------------------------------

DescentTrajectory::DescentTrajectory(const DescentConfig& c, YawConfig yaw)
    : Trajectory(yaw), c_(c) {
  const double distance = (touchdown_W() - c.start_m).norm();
  if (!(distance > 0.0) || !(c.mean_speed_mps > 0.0)) {
    throw std::invalid_argument("descent: start and touchdown coincide, or the speed is zero");
  }
  t_descent_ = distance / c.mean_speed_mps;
}

Eigen::Vector3d DescentTrajectory::touchdown_W() const {
  return {c_.touchdown_m.x(), c_.touchdown_m.y(), c_.touchdown_height_m};
}

PathSample DescentTrajectory::path(double t_s) const {
  const Eigen::Vector3d delta = touchdown_W() - c_.start_m;
  const double T = t_descent_;
  const double u = (t_s - c_.start_time_s) / T;  // Septic clamps to [0, 1]
  PathSample p;
  p.p_W = c_.start_m + delta * Septic::s(u);
  if (u > 0.0 && u < 1.0) {
    p.v_W = delta * (Septic::ds(u) / T);
    p.a_W = delta * (Septic::dds(u) / (T * T));
    p.j_W = delta * (Septic::ddds(u) / (T * T * T));
  }
  return p;
}

// ---------------------------------------------------------------------------------------------

HoverTrajectory::HoverTrajectory(const HoverConfig& c, YawConfig yaw) : Trajectory(yaw), c_(c) {
  for (int i = 0; i < 3; ++i) {
    if (!(c.sway_period_s[i] > 0.0)) throw std::invalid_argument("hover: sway period must be > 0");
  }
}

PathSample HoverTrajectory::path(double t_s) const {
  PathSample p;
  p.p_W = c_.position_m;
  for (int i = 0; i < 3; ++i) {
    const double a = c_.sway_amplitude_m[i];
    if (a == 0.0) continue;
    const double w = kTwoPi / c_.sway_period_s[i];
    const double s = std::sin(w * t_s), co = std::cos(w * t_s);
    p.p_W[i] += a * s;
    p.v_W[i] = a * w * co;
    p.a_W[i] = -a * w * w * s;
    p.j_W[i] = -a * w * w * w * co;
  }
  return p;
}

// ---------------------------------------------------------------------------------------------

std::shared_ptr<const Trajectory> make_trajectory(const TrajectoryConfig& config,
                                                  double duration_s) {
  struct Visitor {
    const TrajectoryConfig& c;
    double T;
    std::shared_ptr<const Trajectory> operator()(const ZigzagConfig& z) const {
      return std::make_shared<ZigzagTrajectory>(z, c.yaw, T);
    }
    std::shared_ptr<const Trajectory> operator()(const SquareSpiralConfig& s) const {
      return std::make_shared<SquareSpiralTrajectory>(s, c.yaw, T);
    }
    std::shared_ptr<const Trajectory> operator()(const DescentConfig& d) const {
      return std::make_shared<DescentTrajectory>(d, c.yaw);
    }
    std::shared_ptr<const Trajectory> operator()(const HoverConfig& h) const {
      return std::make_shared<HoverTrajectory>(h, c.yaw);
    }
  };
  return std::visit(Visitor{config, duration_s}, config.shape);
}

TrajectoryStats summarize(const Trajectory& trajectory, double duration_s, double dt_s) {
  const int n = std::max(2, static_cast<int>(std::ceil(duration_s / dt_s)));
  TrajectoryStats s;
  s.min_W.setConstant(std::numeric_limits<double>::infinity());
  s.max_W.setConstant(-std::numeric_limits<double>::infinity());
  s.min_horizontal_speed_mps = std::numeric_limits<double>::infinity();
  const double h = duration_s / n;
  for (int i = 0; i <= n; ++i) {
    const PathSample p = trajectory.path(i * h);
    s.min_W = s.min_W.cwiseMin(p.p_W);
    s.max_W = s.max_W.cwiseMax(p.p_W);
    const double vh = p.v_W.head<2>().norm();
    s.max_horizontal_speed_mps = std::max(s.max_horizontal_speed_mps, vh);
    s.min_horizontal_speed_mps = std::min(s.min_horizontal_speed_mps, vh);
    s.max_speed_mps = std::max(s.max_speed_mps, p.v_W.norm());
    s.max_acceleration_mps2 = std::max(s.max_acceleration_mps2, p.a_W.norm());
  }
  s.mean_horizontal_speed_mps = mean_horizontal_speed(
      [&](double t) { return Eigen::Vector2d(trajectory.path(t).v_W.head<2>()); }, duration_s, n);
  return s;
}

}  // namespace mmeloc::scenario
