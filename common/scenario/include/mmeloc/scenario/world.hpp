#pragma once
// The scenario world model: one seeded, deterministic description of everything the simulated
// sensors (event camera, radar, IMU) observe, queried by time. All queries are const and
// side-effect free, so several simulators may share one World (also across threads).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <memory>
#include <vector>

#include "mmeloc/scenario/distractors.hpp"
#include "mmeloc/scenario/drone_model.hpp"
#include "mmeloc/scenario/occlusion.hpp"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/scenario/scene.hpp"
#include "mmeloc/scenario/trajectory.hpp"

namespace mmeloc::scenario {

/// One rotor at one instant.
struct RotorState {
  Eigen::Vector3d hub_W = Eigen::Vector3d::Zero();  ///< [m] hub position in W
  double phase_rad = 0.0;  ///< [rad] 2 pi rev_per_s t + offset (unwrapped, in the spin sense)
  double blade_azimuth_D_rad = 0.0;  ///< [rad] blade 0 about +z_D, wrapped to [-pi, pi)
  double rev_per_s = 0.0;            ///< [rev/s]
  double radius_m = 0.0;             ///< [m]
  int blade_count = 2;
  SpinDirection spin = SpinDirection::kCounterClockwise;
};

/// Full state of a drone (the target, id 0, or another drone).
struct DroneState {
  int id = kTargetDroneId;
  double t_s = 0.0;                                          ///< [s]
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();             ///< [m] body origin in W
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();             ///< [m/s]
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();             ///< [m/s^2]
  Eigen::Vector3d j_W = Eigen::Vector3d::Zero();             ///< [m/s^3]
  Eigen::Quaterniond q_WD = Eigen::Quaterniond::Identity();  ///< p_W = q_WD p_D + p_W
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();         ///< [rad/s] body rate in D
  double yaw_rad = 0.0;                                      ///< [rad] ZYX yaw
  double thrust_N = 0.0;  ///< [N] total thrust m |a - g| along z_D
  std::vector<RotorState> rotors;
};

/// Ground truth of the target drone, as published beside the sensor data.
struct GroundTruth {
  std::int64_t stamp_ns = 0;                      ///< [ns] from the scenario start
  double t_s = 0.0;                               ///< [s]
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  ///< [m] body origin in W
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  ///< [m/s]
  Eigen::Quaterniond q_WD = Eigen::Quaterniond::Identity();
  Eigen::Vector3d omega_D = Eigen::Vector3d::Zero();  ///< [rad/s]
};

class World {
 public:
  /// Realises the scenario for `seed`: rotor speed spreads and phases, ball launches.
  World(ScenarioConfig config, std::uint64_t seed);
  /// Uses the scenario's own default seed.
  explicit World(ScenarioConfig config);

  /// Target drone at `t_s` seconds from the scenario start.
  DroneState drone(double t_s) const;
  DroneState drone_at_ns(std::int64_t t_ns) const;
  GroundTruth ground_truth(double t_s) const;

  /// Every distractor (active or not) at `t_s`, in id order.
  std::vector<DistractorState> distractors(double t_s) const;
  /// The other drones (ids from the distractor list) at `t_s`.
  std::vector<DroneState> other_drones(double t_s) const;
  /// The camera occluder for the target drone at `t_s`.
  Occluder occluder(double t_s) const;

  const ScenarioConfig& config() const { return config_; }
  const Scene& scene() const { return config_.scene; }
  const Trajectory& trajectory() const { return *trajectory_; }
  /// The target drone with this seed's rotor speeds and phase offsets.
  const DroneModel& drone_model() const { return drone_model_; }
  const std::vector<DroneModel>& other_drone_models() const { return other_models_; }
  /// Every ball throw of the scenario, sorted by id.
  const std::vector<BallThrow>& ball_throws() const { return throws_; }
  std::uint64_t seed() const { return seed_; }
  double duration_s() const { return config_.duration_s; }

 private:
  struct OtherDrone {
    int id;
    std::shared_ptr<const Trajectory> trajectory;
  };
  DroneState drone_state(int id, const DroneModel& model, const Trajectory& trajectory,
                         double t_s) const;

  ScenarioConfig config_;
  std::uint64_t seed_;
  std::shared_ptr<const Trajectory> trajectory_;
  DroneModel drone_model_;
  std::vector<DroneModel> other_models_;
  std::vector<OtherDrone> other_drones_;
  std::vector<BallThrow> throws_;
};

/// The ground-truth record of a drone state.
GroundTruth to_ground_truth(const DroneState& state);

}  // namespace mmeloc::scenario
