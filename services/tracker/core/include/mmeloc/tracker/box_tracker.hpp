#pragma once
/// @file
/// Kalman box tracking with IoU association (paper §4.1.2).
///
/// One filter per object, state s = [cx, cy, vx, vy, w, h]: the box centre [px] under a constant-
/// velocity model driven by white acceleration (PSD q_a), the box size [px] as a random walk
/// (PSD q_s). Over a step dt:
///   centre/velocity per axis:  F = [1 dt; 0 1],  Q = q_a [dt^3/3 dt^2/2; dt^2/2 dt]
///   size per axis:             F = 1,            Q = q_s dt
/// measured z = [cx, cy, w, h] of a proposal with R = diag(sc^2, sc^2, ss^2, ss^2).
/// Every slice each prediction is associated with the proposal of largest IoU (greedy over all
/// pairs, best IoU first, IoU >= threshold); the chosen proposal updates the filter. Unmatched
/// proposals start tentative tracks, confirmed after `confirm_hits` associations; tracks die
/// after `max_misses` (tentative: `tentative_max_misses`) consecutive misses. Ids are never
/// reused.

#include <Eigen/Core>
#include <cstdint>
#include <span>
#include <vector>

#include "mmeloc/tracker/params.hpp"
#include "mmeloc/tracker/types.hpp"

namespace mmeloc::tracker {

struct KfTrack {
  using State = Eigen::Matrix<double, 6, 1>;
  using Cov = Eigen::Matrix<double, 6, 6>;

  std::uint32_t id = 0;
  TrackState state = TrackState::kTentative;
  State s = State::Zero();  ///< [px, px, px/s, px/s, px, px]
  Cov P = Cov::Identity();
  std::uint32_t hits = 0;
  std::uint32_t misses = 0;
  std::int64_t created_ns = 0;  ///< [ns]
  std::int64_t t_ns = 0;        ///< [ns] time of the state
  int proposal = -1;  ///< index of the proposal that updated the track in the last update, or -1

  [[nodiscard]] Box box() const;
  [[nodiscard]] Eigen::Vector2d velocity() const { return {s(2), s(3)}; }
};

class BoxTracker {
 public:
  explicit BoxTracker(const KalmanParams& params);

  /// Removes the tracks reported lost last time, predicts every track to t_ns, associates the
  /// proposals, updates, starts and ends tracks. A confirmed or coasting track also takes the
  /// unassociated proposals lying mostly inside its predicted box (absorb_inside_fraction) and is
  /// corrected with their union, if that passes the size gate: an airframe whose rotor discs fall
  /// apart into several clusters stays one whole-airframe track instead of a track per disc.
  void update(std::int64_t t_ns, std::span<const Proposal> proposals);

  /// Live tracks after the last update, plus those that died in it (state kLost), in creation
  /// order.
  [[nodiscard]] const std::vector<KfTrack>& tracks() const { return tracks_; }
  [[nodiscard]] std::uint64_t created() const { return created_; }
  [[nodiscard]] std::uint64_t deleted() const { return deleted_; }
  void reset();

 private:
  void predict(KfTrack& t, double dt_s) const;
  void correct(KfTrack& t, const Box& z) const;
  /// A confirmed track's size gate: z's area within max_area_ratio of the predicted box's.
  [[nodiscard]] bool within_size_gate(const Box& z, const Box& predicted) const;

  KalmanParams params_;
  std::vector<KfTrack> tracks_;
  std::uint32_t next_id_ = 1;
  std::uint64_t created_ = 0;
  std::uint64_t deleted_ = 0;
  struct Pair {
    double iou;
    std::uint32_t track;
    std::uint32_t proposal;
  };
  std::vector<Pair> pairs_;
  std::vector<char> proposal_taken_;
  std::vector<Box> measured_;            // per track: its proposal with the proposals it absorbed
  std::vector<std::uint32_t> absorbed_;  // proposals one track absorbs (scratch)
};

}  // namespace mmeloc::tracker
