#include "mmeloc/tracker/alignment.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace mmeloc::tracker {

ConsistencyAlignment::ConsistencyAlignment(const AlignmentParams& params,
                                           const geometry::PinholeCamera& camera)
    : params_(params), camera_(camera) {}

Eigen::Vector3d ConsistencyAlignment::ray_through(const Box& box) const {
  return camera_.back_project(box.centre());
}

double ConsistencyAlignment::angular_half_extent(const Box& box, const Eigen::Vector3d& ray) const {
  double widest = 0.0;
  const double xs[2] = {box.x, box.x + box.w};
  const double ys[2] = {box.y, box.y + box.h};
  for (double x : xs) {
    for (double y : ys) {
      const Eigen::Vector3d corner = camera_.back_project({x, y});
      widest = std::max(widest, std::acos(std::clamp(corner.dot(ray), -1.0, 1.0)));
    }
  }
  return widest;
}

double ConsistencyAlignment::depth_gate(double half_angle_rad, double along) const {
  return params_.range_gate_m +
         along * std::tan(std::min(half_angle_rad, 0.5 * std::numbers::pi - 0.1));
}

void ConsistencyAlignment::align(std::span<const Box> boxes, const RadarScanE& scan,
                                 std::vector<BoxAlignment>& out, std::vector<int>& owner,
                                 std::span<const RangePrior> priors) const {
  out.resize(boxes.size());
  for (auto& a : out) {
    a.points.clear();
    a.score = 0.0;
  }
  owner.assign(scan.points.size(), -1);
  if (boxes.empty() || scan.points.empty()) return;

  // Each point's relatively nearest box (d_perp / gate), if any box's gates admit it.
  std::vector<Eigen::Vector3d>& rays = rays_;
  std::vector<double>& max_angle = max_angle_;
  std::vector<double>& half_angle = half_angle_;
  rays.resize(boxes.size());
  max_angle.resize(boxes.size());
  half_angle.resize(boxes.size());
  const double margin = params_.angle_margin_deg * std::numbers::pi / 180.0;
  for (std::size_t b = 0; b < boxes.size(); ++b) {
    rays[b] = ray_through(boxes[b]);
    half_angle[b] = angular_half_extent(boxes[b], rays[b]);
    max_angle[b] = half_angle[b] + margin;
  }
  const bool have_priors = priors.size() == boxes.size();
  candidates_.resize(boxes.size());
  for (auto& c : candidates_) c.clear();
  for (std::size_t i = 0; i < scan.points.size(); ++i) {
    const Eigen::Vector3d& P = scan.points[i].p_E;
    int best_box = -1;
    double best = 1.0;
    double best_along = 0.0;
    for (std::size_t b = 0; b < boxes.size(); ++b) {
      const double along = rays[b].dot(P);
      if (!(along > 0.0)) continue;
      const double perp = (P - along * rays[b]).norm();
      // The perpendicular gate grows with the range; a large drone is wider still (an M30T's
      // rotor tips lie 0.6 m off its centre, beyond the 0.48 m gate at 5.5 m), and the radar's
      // coarse angles scatter its points further: a point inside the box's own cone widened by
      // the angle margin (what the angle gate admits) is admitted too.
      const double gate =
          std::max(params_.perp_base_m + params_.perp_per_m * along,
                   along * std::tan(std::min(max_angle[b], 0.5 * std::numbers::pi - 0.1)));
      const double ratio = perp / gate;
      if (ratio > 1.0) continue;
      const double angle = std::atan2(perp, along);
      if (angle > max_angle[b]) continue;
      // The prior is the object's centroid: its points lie within half its depth extent of it.
      if (have_priors && priors[b].valid &&
          std::abs(P.norm() - priors[b].distance_m) >
              0.5 * depth_gate(half_angle[b], priors[b].distance_m) + priors[b].slack_m) {
        continue;
      }
      if (ratio < best) {
        best = ratio;
        best_box = static_cast<int>(b);
        best_along = along;
      }
    }
    if (best_box >= 0) {
      candidates_[static_cast<std::size_t>(best_box)].push_back(
          {static_cast<std::uint32_t>(i), best_along, best});
    }
  }

  for (std::size_t b = 0; b < boxes.size(); ++b) {
    auto& cand = candidates_[b];
    if (cand.empty()) continue;
    std::sort(cand.begin(), cand.end(),
              [](const Candidate& a, const Candidate& c) { return a.along < c.along; });
    // The nearest candidate along the ray whose range gate holds enough points.
    for (std::size_t s = 0; s < cand.size(); ++s) {
      std::size_t end = s;
      const double gate = depth_gate(half_angle[b], cand[s].along);
      while (end < cand.size() && cand[end].along - cand[s].along <= gate) ++end;
      if (end - s < static_cast<std::size_t>(std::max(1, params_.min_points))) continue;
      double ratio_sum = 0.0;
      for (std::size_t k = s; k < end; ++k) {
        out[b].points.push_back(cand[k].point);
        owner[cand[k].point] = static_cast<int>(b);
        ratio_sum += cand[k].ratio;
      }
      out[b].score = std::clamp(1.0 - ratio_sum / static_cast<double>(end - s), 0.0, 1.0);
      break;
    }
  }
}

}  // namespace mmeloc::tracker
