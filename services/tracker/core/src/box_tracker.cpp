#include "mmeloc/tracker/box_tracker.hpp"

#include <Eigen/Cholesky>
#include <algorithm>

namespace mmeloc::tracker {

Box KfTrack::box() const {
  // The size is a random walk and may dip below a pixel right after a poor measurement.
  return Box::from_centre(s(0), s(1), std::max(1.0, s(4)), std::max(1.0, s(5)));
}

BoxTracker::BoxTracker(const KalmanParams& params) : params_(params) {}

void BoxTracker::reset() {
  tracks_.clear();
  // Ids keep counting: a reset run must not hand out an id twice.
}

void BoxTracker::predict(KfTrack& t, double dt_s) const {
  if (dt_s <= 0.0) return;
  KfTrack::Cov F = KfTrack::Cov::Identity();
  F(0, 2) = dt_s;
  F(1, 3) = dt_s;
  KfTrack::Cov Q = KfTrack::Cov::Zero();
  const double qa = params_.accel_psd_px2_s3;
  const double dt2 = dt_s * dt_s, dt3 = dt2 * dt_s;
  for (int a = 0; a < 2; ++a) {
    Q(a, a) = qa * dt3 / 3.0;
    Q(a, a + 2) = Q(a + 2, a) = qa * dt2 / 2.0;
    Q(a + 2, a + 2) = qa * dt_s;
  }
  Q(4, 4) = Q(5, 5) = params_.size_psd_px2_s * dt_s;
  t.s = F * t.s;
  t.P = F * t.P * F.transpose() + Q;
}

void BoxTracker::correct(KfTrack& t, const Box& z) const {
  Eigen::Matrix<double, 4, 6> H = Eigen::Matrix<double, 4, 6>::Zero();
  H(0, 0) = H(1, 1) = H(2, 4) = H(3, 5) = 1.0;
  const Eigen::Vector4d zv(z.cx(), z.cy(), z.w, z.h);
  Eigen::Matrix4d R = Eigen::Matrix4d::Zero();
  R(0, 0) = R(1, 1) = params_.sigma_centre_px * params_.sigma_centre_px;
  R(2, 2) = R(3, 3) = params_.sigma_size_px * params_.sigma_size_px;
  const Eigen::Vector4d innovation = zv - H * t.s;
  const Eigen::Matrix4d S = H * t.P * H.transpose() + R;
  const Eigen::Matrix<double, 6, 4> K =
      t.P * H.transpose() * S.ldlt().solve(Eigen::Matrix4d::Identity());
  t.s += K * innovation;
  // Joseph form: stays symmetric positive definite over the ~10^6 updates of a long run.
  const KfTrack::Cov I_KH = KfTrack::Cov::Identity() - K * H;
  t.P = I_KH * t.P * I_KH.transpose() + K * R * K.transpose();
}

bool BoxTracker::within_size_gate(const Box& z, const Box& predicted) const {
  const double a = z.area(), ap = predicted.area();
  return a <= params_.max_area_ratio * ap && a * params_.max_area_ratio >= ap;
}

void BoxTracker::update(std::int64_t t_ns, std::span<const Proposal> proposals) {
  // Tracks reported lost in the previous update go now.
  std::erase_if(tracks_, [](const KfTrack& t) { return t.state == TrackState::kLost; });

  for (KfTrack& t : tracks_) {
    predict(t, 1e-9 * static_cast<double>(t_ns - t.t_ns));
    t.t_ns = std::max(t.t_ns, t_ns);
    t.proposal = -1;
  }

  // Greedy association, largest IoU first.
  pairs_.clear();
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    const Box predicted = tracks_[i].box();
    const bool gate_size = tracks_[i].state != TrackState::kTentative;
    for (std::size_t j = 0; j < proposals.size(); ++j) {
      if (gate_size && !within_size_gate(proposals[j].box, predicted)) continue;
      const double o = iou(predicted, proposals[j].box);
      if (o >= params_.iou_threshold && o > 0.0) {
        pairs_.push_back({o, static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)});
      }
    }
  }
  std::sort(pairs_.begin(), pairs_.end(), [](const Pair& a, const Pair& b) {
    if (a.iou != b.iou) return a.iou > b.iou;
    if (a.track != b.track) return a.track < b.track;  // older track first on ties
    return a.proposal < b.proposal;
  });
  proposal_taken_.assign(proposals.size(), 0);
  for (const Pair& pr : pairs_) {
    KfTrack& t = tracks_[pr.track];
    if (t.proposal >= 0 || proposal_taken_[pr.proposal]) continue;
    t.proposal = static_cast<int>(pr.proposal);
    proposal_taken_[pr.proposal] = 1;
  }

  // Absorption: parts of a track's object that the detector left as proposals of their own.
  measured_.assign(tracks_.size(), Box{});
  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    KfTrack& t = tracks_[i];
    if (t.proposal >= 0) measured_[i] = proposals[static_cast<std::size_t>(t.proposal)].box;
    if (t.state == TrackState::kTentative || params_.absorb_inside_fraction <= 0.0) continue;
    const Box predicted = t.box();
    Box merged = measured_[i];
    bool have = t.proposal >= 0;
    absorbed_.clear();
    for (std::size_t j = 0; j < proposals.size(); ++j) {
      if (proposal_taken_[j]) continue;
      const Box& b = proposals[j].box;
      if (intersection_area(predicted, b) < params_.absorb_inside_fraction * b.area()) continue;
      merged = have ? bounding_box(merged, b) : b;
      have = true;
      absorbed_.push_back(static_cast<std::uint32_t>(j));
    }
    if (absorbed_.empty()) continue;
    if (!within_size_gate(merged, predicted)) continue;
    for (std::uint32_t j : absorbed_) proposal_taken_[j] = 1;
    if (t.proposal < 0) t.proposal = static_cast<int>(absorbed_.front());
    measured_[i] = merged;
  }

  for (std::size_t i = 0; i < tracks_.size(); ++i) {
    KfTrack& t = tracks_[i];
    if (t.proposal >= 0) {
      correct(t, measured_[i]);
      ++t.hits;
      t.misses = 0;
      if (t.state == TrackState::kTentative &&
          t.hits >= static_cast<std::uint32_t>(params_.confirm_hits)) {
        t.state = TrackState::kConfirmed;
      } else if (t.state == TrackState::kCoasting) {
        t.state = TrackState::kConfirmed;
      }
    } else {
      ++t.misses;
      if (t.state == TrackState::kTentative) {
        if (t.misses > static_cast<std::uint32_t>(params_.tentative_max_misses)) {
          t.state = TrackState::kLost;
        }
      } else if (t.misses > static_cast<std::uint32_t>(params_.max_misses)) {
        t.state = TrackState::kLost;
      } else {
        t.state = TrackState::kCoasting;
      }
      if (t.state == TrackState::kLost) ++deleted_;
    }
  }

  // Births.
  for (std::size_t j = 0; j < proposals.size(); ++j) {
    if (proposal_taken_[j]) continue;
    KfTrack t;
    t.id = next_id_++;
    t.created_ns = t_ns;
    t.t_ns = t_ns;
    const Box& b = proposals[j].box;
    t.s << b.cx(), b.cy(), 0.0, 0.0, b.w, b.h;
    t.P = KfTrack::Cov::Zero();
    const double sc2 = params_.sigma_centre_px * params_.sigma_centre_px;
    const double ss2 = params_.sigma_size_px * params_.sigma_size_px;
    const double sv2 = params_.sigma_init_velocity_px_s * params_.sigma_init_velocity_px_s;
    t.P.diagonal() << sc2, sc2, sv2, sv2, ss2, ss2;
    t.hits = 1;
    t.proposal = static_cast<int>(j);
    t.state = params_.confirm_hits <= 1 ? TrackState::kConfirmed : TrackState::kTentative;
    tracks_.push_back(t);
    ++created_;
  }
}

}  // namespace mmeloc::tracker
