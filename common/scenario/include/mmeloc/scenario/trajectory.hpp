#pragma once
// Flight paths of a drone in the pad frame W (origin at the sensor platform, z up). Every
// trajectory gives position, velocity, acceleration and jerk in closed form at any time; nothing
// is differentiated numerically. Yaw comes from a separate policy (fixed, constant rate, or the
// direction of horizontal travel).

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string_view>
#include <utility>
#include <variant>

#include "mmeloc/scenario/smooth_wave.hpp"

namespace mmeloc::scenario {

/// The paper's velocity classes (section 6.3): mean horizontal speed slow < 0.5 m/s,
/// 0.5 <= medium < 1, 1 <= rapid < 1.5.
enum class SpeedBand { kSlow, kMedium, kRapid };

/// [m/s] speed a band's scenarios fly at: 0.3, 0.75, 1.25 (inside the band, clear of its edges).
double speed_band_target(SpeedBand band);
/// [m/s] the band's half-open interval [min, max).
std::pair<double, double> speed_band_limits(SpeedBand band);
std::string_view to_string(SpeedBand band);

enum class YawMode {
  kFixed,         ///< yaw = initial
  kConstantRate,  ///< yaw = initial + rate t
  kHeading,       ///< yaw = atan2(v_y, v_x): nose along the horizontal velocity
};

struct YawConfig {
  YawMode mode = YawMode::kFixed;
  double initial_rad = 0.0;     ///< [rad] about z_W, from x_W
  double rate_rad_per_s = 0.0;  ///< [rad/s] kConstantRate only
};

/// Zigzag over a rectangle (the paper's default flight): fast legs along x_W sweep the area's
/// length back and forth while y_W crosses its width slowly, so successive legs are offset in y
/// and the path covers the area; altitude oscillates sinusoidally inside its band.
struct ZigzagConfig {
  Eigen::Vector2d center_m{0.0, 0.0};  ///< [m] area centre (x, y) in W
  Eigen::Vector2d area_m{3.0, 2.0};    ///< [m] extent along x_W (legs) and y_W (sweep)
  double altitude_min_m = 3.0;         ///< [m] band of z_W
  double altitude_max_m = 4.0;         ///< [m]
  double altitude_period_s = 12.0;     ///< [s] period of the altitude oscillation
  int legs_per_sweep = 6;              ///< x legs flown while y crosses the area once
  double turn_overshoot_m = 0.4;  ///< [m] distance a leg reversal travels past the straight leg
  double mean_speed_mps = 0.75;   ///< [m/s] mean horizontal speed over the scenario duration
};

/// Square spiral (the paper's airport case): a square loop whose half-side shrinks (or grows)
/// linearly in time, corners blended smoothly, altitude moving smoothly from start to end.
struct SquareSpiralConfig {
  Eigen::Vector2d center_m{0.0, 0.0};  ///< [m]
  double start_half_side_m = 1.5;      ///< [m] half-side at t = 0
  double end_half_side_m = 0.5;        ///< [m] half-side at the end of the scenario
  double start_altitude_m = 4.0;       ///< [m]
  double end_altitude_m = 3.0;         ///< [m]
  double corner_fraction = 0.3;  ///< [0..1) share of each side's length spent in the corner blend
  double mean_speed_mps = 0.75;  ///< [m/s] mean horizontal speed over the scenario duration
};

/// Straight descent from `start_m` onto the pad, with a septic (jerk-continuous) speed profile
/// ending at rest `touchdown_height_m` above the touchdown point; the drone then holds there.
struct DescentConfig {
  Eigen::Vector3d start_m{0.0, 0.0, 5.0};  ///< [m] in W
  Eigen::Vector2d touchdown_m{0.0, 0.0};   ///< [m] (x, y) in W
  double touchdown_height_m = 0.3;         ///< [m] z at the end of the descent
  double start_time_s = 0.0;               ///< [s] hover at start_m until then
  double mean_speed_mps = 0.5;             ///< [m/s] mean speed along the path during the descent
};

/// Hover at a point with an optional sinusoidal sway per axis.
struct HoverConfig {
  Eigen::Vector3d position_m{0.0, 0.0, 3.5};                   ///< [m] in W
  Eigen::Vector3d sway_amplitude_m = Eigen::Vector3d::Zero();  ///< [m] per axis of W
  Eigen::Vector3d sway_period_s{1.0, 1.0, 1.0};                ///< [s] per axis
};

using TrajectoryShape = std::variant<ZigzagConfig, SquareSpiralConfig, DescentConfig, HoverConfig>;

struct TrajectoryConfig {
  TrajectoryShape shape = ZigzagConfig{};
  YawConfig yaw;
  /// The band named in the file, if the speed was given as a band (the mean speed inside the
  /// shape config is then the band's target).
  std::optional<SpeedBand> speed_band;
};

/// Position and its analytic time derivatives, in W.
struct PathSample {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m]
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  ///< [m/s^2]
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();  ///< [m/s^3]
};

struct TrajectorySample : PathSample {
  double yaw_rad = 0.0;             ///< [rad] ZYX yaw of the body about z_W
  double yaw_rate_rad_per_s = 0.0;  ///< [rad/s] d(yaw)/dt
};

class Trajectory {
 public:
  explicit Trajectory(YawConfig yaw) : yaw_(yaw) {}
  virtual ~Trajectory() = default;

  /// Path plus yaw at `t_s` seconds from the scenario start (any t; shapes are defined for all
  /// times, a descent holds before its start and after touchdown).
  TrajectorySample at(double t_s) const;
  virtual PathSample path(double t_s) const = 0;
  virtual std::string_view kind() const = 0;
  const YawConfig& yaw() const { return yaw_; }

 private:
  YawConfig yaw_;
};

/// Zigzag: x = c_x + X(lambda t), y = c_y + Y(lambda t), z = z_mid + dz sin(2 pi t / T_z), where
/// X and Y are unit-rate SmoothWave triangles (X: amplitude L_x/2, leg speed 1; Y: amplitude
/// L_y/2, leg speed r_y chosen so one Y half-period spans `legs_per_sweep` X half-periods, both
/// reversals overshooting `turn_overshoot_m` (capped at half the y amplitude for Y)). The time
/// scale lambda [1/s] is solved so that the mean horizontal speed over [0, duration] equals the
/// configured mean: the horizontal path shape is fixed, so mean speed = (arc length of the unit
/// shape up to lambda T) / T, which is monotone in lambda and inverted on a fine cumulative
/// Simpson table. At t = 0 the drone is at x = c_x moving +x, at y = c_y - L_y/2 (v_y = 0), at
/// z_mid rising. It never leaves the rectangle or the altitude band (|X| <= L_x/2 exactly).
class ZigzagTrajectory final : public Trajectory {
 public:
  ZigzagTrajectory(const ZigzagConfig& c, YawConfig yaw, double duration_s);
  PathSample path(double t_s) const override;
  std::string_view kind() const override { return "zigzag"; }
  double lambda_per_s() const { return lambda_; }    ///< [1/s] = x leg speed [m/s]
  double y_leg_speed_ratio() const { return r_y_; }  ///< y leg speed / x leg speed
  double y_turn_overshoot_m() const { return e_y_; }
  const ZigzagConfig& config() const { return c_; }

 private:
  ZigzagConfig c_;
  SmoothWave x_, y_;  // unit-rate shape
  double r_y_ = 0.0, e_y_ = 0.0;
  double sigma0_x_ = 0.0, sigma0_y_ = 0.0;  // [m] unit-shape phase at t = 0
  double lambda_ = 0.0;
};

/// Square spiral: p_xy = c + h(t) Q(sigma(t)), z = z0 + (z1 - z0) s(t / T) with the septic s
/// (vertical velocity and acceleration zero at both ends). Q is the unit square loop (half-side
/// 1, counter-clockwise, unit speed along the sides) made of two SmoothWave trapezoids,
/// y(sigma) = -x(sigma + P/4), whose corners blend over a share `corner_fraction` of each side;
/// Q(0) = (1, 0), the middle of the +x side, moving +y. The half-side changes linearly,
/// h(t) = h0 + k t with k = (h1 - h0) / T, and the loop parameter advances at sigma' = V / h so
/// the speed along the sides stays V however small the square gets:
///   sigma(t) = (V / k) ln(1 + k t / h0)   (V t / h0 when k = 0),   sigma'' = -V k / h^2,
///   v = k Q + V dQ,   a = sigma' (k dQ + V d2Q),
///   j = sigma'' (k dQ + V d2Q) + sigma'^2 (k d2Q + V d3Q)
/// with dQ, d2Q, d3Q the derivatives of Q with respect to sigma (h'' = 0). V [m/s] is solved by
/// bisection so that the mean horizontal speed over [0, T] equals the target. Outside [0, T] the
/// half-side is held (k = 0) and sigma keeps advancing at V / h.
class SquareSpiralTrajectory final : public Trajectory {
 public:
  SquareSpiralTrajectory(const SquareSpiralConfig& c, YawConfig yaw, double duration_s);
  PathSample path(double t_s) const override;
  std::string_view kind() const override { return "square_spiral"; }
  double side_speed_mps() const { return speed_; }           ///< [m/s] V
  double loop_period_unit() const { return q_.period_s(); }  ///< sigma per loop (= 8)
  /// Loop parameter at t (the closed form above).
  double sigma(double t_s) const;
  const SquareSpiralConfig& config() const { return c_; }

 private:
  WaveSample qx(double sigma) const;
  WaveSample qy(double sigma) const;
  SquareSpiralConfig c_;
  SmoothWave q_;
  double duration_ = 0.0;
  double speed_ = 0.0;
};

/// Descent: for u = (t - t0) / T_d in [0, 1], p = p0 + (p1 - p0) s(u) with the septic s,
/// T_d = |p1 - p0| / mean speed; v = (p1 - p0) s'(u) / T_d, a = (p1 - p0) s''(u) / T_d^2,
/// j = (p1 - p0) s'''(u) / T_d^3. Velocity, acceleration and jerk are zero at both ends; the peak
/// speed is 35/16 of the mean. Before t0 the drone hovers at p0, after t0 + T_d at p1.
class DescentTrajectory final : public Trajectory {
 public:
  DescentTrajectory(const DescentConfig& c, YawConfig yaw);
  PathSample path(double t_s) const override;
  std::string_view kind() const override { return "descent"; }
  double descent_duration_s() const { return t_descent_; }
  double touchdown_time_s() const { return c_.start_time_s + t_descent_; }
  Eigen::Vector3d touchdown_W() const;
  const DescentConfig& config() const { return c_; }

 private:
  DescentConfig c_;
  double t_descent_ = 0.0;
};

/// Hover: p = p0 + A (.) sin(2 pi t / T) per axis (no sway when A = 0).
class HoverTrajectory final : public Trajectory {
 public:
  HoverTrajectory(const HoverConfig& c, YawConfig yaw);
  PathSample path(double t_s) const override;
  std::string_view kind() const override { return "hover"; }
  const HoverConfig& config() const { return c_; }

 private:
  HoverConfig c_;
};

/// Builds the trajectory a config describes; `duration_s` is the scenario length (the zigzag and
/// the spiral calibrate their speed over it). Throws std::invalid_argument on an impossible shape.
std::shared_ptr<const Trajectory> make_trajectory(const TrajectoryConfig& config,
                                                  double duration_s);

/// Figures of a trajectory over [0, duration], sampled every `dt_s`.
struct TrajectoryStats {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();  ///< [m] per-axis minimum position
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();  ///< [m] per-axis maximum position
  double mean_horizontal_speed_mps = 0.0;           ///< [m/s] (Simpson's rule on |v_xy|)
  double max_horizontal_speed_mps = 0.0;            ///< [m/s]
  double max_speed_mps = 0.0;                       ///< [m/s] 3-D
  double max_acceleration_mps2 = 0.0;               ///< [m/s^2] 3-D
  double min_horizontal_speed_mps = 0.0;            ///< [m/s]
};
TrajectoryStats summarize(const Trajectory& trajectory, double duration_s, double dt_s = 1e-3);

}  // namespace mmeloc::scenario
