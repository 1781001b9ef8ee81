#include "mmeloc/scenario/world.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "mmeloc/scenario/attitude.hpp"
#include "mmeloc/scenario/random.hpp"
#include "mmeloc/scenario/time.hpp"

namespace mmeloc::scenario {

namespace {
constexpr double kTwoPi = 2.0 * std::numbers::pi;
}  // namespace

World::World(ScenarioConfig config, std::uint64_t seed) : config_(std::move(config)), seed_(seed) {
  trajectory_ = make_trajectory(config_.trajectory, config_.duration_s);
  {
    std::mt19937_64 rng = make_rng(seed_, "drone.rotors");
    drone_model_ = realise_drone(config_.drone.model, config_.drone.rev_per_s_spread,
                                 config_.drone.phase_offsets_rad, rng);
  }
  for (std::size_t i = 0; i < config_.distractors.size(); ++i) {
    const int index = static_cast<int>(i);
    if (const auto* balls = std::get_if<BallSourceConfig>(&config_.distractors[i])) {
      const auto drawn = draw_ball_throws(*balls, index, seed_);
      throws_.insert(throws_.end(), drawn.begin(), drawn.end());
    } else if (const auto* other = std::get_if<OtherDroneConfig>(&config_.distractors[i])) {
      std::mt19937_64 rng = make_rng(seed_, "drone." + std::to_string(index) + ".rotors");
      other_models_.push_back(realise_drone(other->drone.model, other->drone.rev_per_s_spread,
                                            other->drone.phase_offsets_rad, rng));
      YawConfig yaw;
      yaw.initial_rad = other->yaw_rad;
      other_drones_.push_back(
          {distractor_id(index), std::make_shared<HoverTrajectory>(other->hover, yaw)});
    }
  }
}

World::World(ScenarioConfig config) : World(config, config.seed) {}

DroneState World::drone_state(int id, const DroneModel& model, const Trajectory& trajectory,
                              double t_s) const {
  const TrajectorySample ts = trajectory.at(t_s);
  const Attitude att = multirotor_attitude(ts.a_W, ts.j_W, ts.yaw_rad, ts.yaw_rate_rad_per_s);
  DroneState s;
  s.id = id;
  s.t_s = t_s;
  s.p_W = ts.p_W;
  s.v_W = ts.v_W;
  s.a_W = ts.a_W;
  s.j_W = ts.j_W;
  s.q_WD = Eigen::Quaterniond(att.R_WD).normalized();
  s.omega_D = att.omega_D;
  s.yaw_rad = ts.yaw_rad;
  s.thrust_N = model.mass_kg * att.specific_force_mps2;
  s.rotors.reserve(model.rotors.size());
  for (const Rotor& r : model.rotors) {
    RotorState rs;
    rs.hub_W = ts.p_W + att.R_WD * r.p_in_D;
    rs.phase_rad = r.phase_rad(t_s);
    rs.blade_azimuth_D_rad = r.blade_azimuth_D_rad(t_s);
    rs.rev_per_s = r.rev_per_s;
    rs.radius_m = r.radius_m;
    rs.blade_count = r.blade_count;
    rs.spin = r.spin;
    s.rotors.push_back(rs);
  }
  return s;
}

DroneState World::drone(double t_s) const {
  return drone_state(kTargetDroneId, drone_model_, *trajectory_, t_s);
}

DroneState World::drone_at_ns(std::int64_t t_ns) const { return drone(to_seconds(t_ns)); }

GroundTruth World::ground_truth(double t_s) const { return to_ground_truth(drone(t_s)); }

GroundTruth to_ground_truth(const DroneState& state) {
  GroundTruth g;
  g.stamp_ns = to_nanoseconds(state.t_s);
  g.t_s = state.t_s;
  g.p_W = state.p_W;
  g.v_W = state.v_W;
  g.q_WD = state.q_WD;
  g.omega_D = state.omega_D;
  return g;
}

std::vector<DroneState> World::other_drones(double t_s) const {
  std::vector<DroneState> out;
  for (std::size_t k = 0; k < other_drones_.size(); ++k) {
    out.push_back(
        drone_state(other_drones_[k].id, other_models_[k], *other_drones_[k].trajectory, t_s));
  }
  return out;
}

std::vector<DistractorState> World::distractors(double t_s) const {
  std::vector<DistractorState> out;
  std::size_t next_throw = 0;
  int other_index = 0;
  for (std::size_t i = 0; i < config_.distractors.size(); ++i) {
    const int index = static_cast<int>(i);
    const DistractorConfig& cfg = config_.distractors[i];
    if (const auto* balls = std::get_if<BallSourceConfig>(&cfg)) {
      // throws_ is ordered by id, i.e. by source then throw.
      for (; next_throw < throws_.size() && throws_[next_throw].source_index == index;
           ++next_throw) {
        const BallThrow& b = throws_[next_throw];
        const double tau = t_s - b.launch_time_s;
        const double tc = std::clamp(tau, 0.0, b.flight_time_s);
        DistractorState d;
        d.id = b.id;
        d.kind = b.kind;
        d.active = tau >= 0.0 && tau <= b.flight_time_s;
        // Ballistic: p = p0 + v0 tau + g tau^2 / 2, v = v0 + g tau.
        d.p_W = b.p0_W + b.v0_W * tc + 0.5 * gravity_W() * tc * tc;
        if (d.active) d.v_W = b.v0_W + gravity_W() * tau;
        d.size_m = balls->diameter_m;
        d.reflectance = balls->reflectance;
        d.rcs_m2 = balls->rcs_m2;
        d.detail = BallDetail{b.throw_index, b.launch_time_s, b.flight_time_s};
        out.push_back(d);
      }
    } else if (const auto* bird = std::get_if<BirdConfig>(&cfg)) {
      const double tau = t_s - bird->start_time_s;
      const double tc = std::clamp(tau, 0.0, bird->end_time_s - bird->start_time_s);
      const double w = kTwoPi * bird->wing_beat_hz;
      DistractorState d;
      d.id = distractor_id(index);
      d.kind = DistractorKind::kBird;
      d.active = t_s >= bird->start_time_s && t_s <= bird->end_time_s;
      d.p_W = bird->start_m + bird->velocity_mps * tc +
              Eigen::Vector3d(0.0, 0.0, bird->bob_amplitude_m * std::sin(w * tc));
      if (d.active) {
        d.v_W = bird->velocity_mps +
                Eigen::Vector3d(0.0, 0.0, bird->bob_amplitude_m * w * std::cos(w * tc));
      }
      d.size_m = bird->wingspan_m;
      d.reflectance = bird->reflectance;
      d.rcs_m2 = bird->rcs_m2;
      d.detail = BirdDetail{w * tc, bird->wing_beat_hz, bird->body_length_m};
      out.push_back(d);
    } else if (const auto* light = std::get_if<BlinkingLightConfig>(&cfg)) {
      const double cycles = light->frequency_hz * t_s + light->phase_cycles;
      DistractorState d;
      d.id = distractor_id(index);
      d.kind = DistractorKind::kBlinkingLight;
      d.active = true;
      d.p_W = light->position_m;
      d.size_m = light->diameter_m;
      d.reflectance = 0.0;
      d.rcs_m2 = light->rcs_m2;
      d.detail = LightDetail{cycles - std::floor(cycles) < light->duty_cycle, light->frequency_hz,
                             light->duty_cycle, light->intensity};
      out.push_back(d);
    } else if (const auto* shadow = std::get_if<ShadowConfig>(&cfg)) {
      const double tau = t_s - shadow->start_time_s;
      const double tc = std::clamp(tau, 0.0, shadow->end_time_s - shadow->start_time_s);
      const Eigen::Vector3d v(shadow->velocity_mps.x(), shadow->velocity_mps.y(), 0.0);
      const Eigen::Vector3d v_hat = v.normalized();
      DistractorState d;
      d.id = distractor_id(index);
      d.kind = DistractorKind::kShadow;
      d.active = t_s >= shadow->start_time_s && t_s <= shadow->end_time_s;
      d.p_W =
          Eigen::Vector3d(shadow->edge_start_m.x(), shadow->edge_start_m.y(), shadow->height_m) +
          v * tc;
      if (d.active) d.v_W = v;
      ShadowDetail sd;
      sd.surface = shadow->surface;
      sd.edge_direction_W = Eigen::Vector3d(-v_hat.y(), v_hat.x(), 0.0);
      sd.shadow_side_W = -v_hat;
      sd.darkness = shadow->darkness;
      d.detail = sd;
      out.push_back(d);
    } else if (std::holds_alternative<OtherDroneConfig>(cfg)) {
      const auto& od = other_drones_[static_cast<std::size_t>(other_index)];
      const DroneModel& model = other_models_[static_cast<std::size_t>(other_index)];
      const PathSample p = od.trajectory->path(t_s);
      DistractorState d;
      d.id = od.id;
      d.kind = DistractorKind::kDrone;
      d.active = true;
      d.p_W = p.p_W;
      d.v_W = p.v_W;
      d.size_m = std::max(model.size_m.x(), model.size_m.y());
      d.reflectance = model.reflectance;
      d.rcs_m2 = model.rcs_m2;
      d.detail = DroneDetail{other_index};
      out.push_back(d);
      ++other_index;
    }
  }
  return out;
}

// Derivation in occlusion.hpp.
Occluder World::occluder(double t_s) const {
  Occluder o;
  o.fraction = config_.occlusion.fraction;
  o.active = o.fraction > 0.0;
  o.hidden_direction_W = direction_W(config_.occlusion.side);
  const DroneState s = drone(t_s);
  const Eigen::Matrix3d R = s.q_WD.toRotationMatrix();
  const Eigen::Vector3d& n = o.hidden_direction_W;
  const Eigen::Vector3d& size = drone_model_.size_m;
  const double h =
      0.5 * (size.x() * std::abs(n.dot(R.col(0))) + size.y() * std::abs(n.dot(R.col(1))) +
             size.z() * std::abs(n.dot(R.col(2))));
  o.boundary_m = n.dot(s.p_W) + h - 2.0 * o.fraction * h;
  return o;
}

}  // namespace mmeloc::scenario
