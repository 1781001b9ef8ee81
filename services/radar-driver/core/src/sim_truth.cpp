#include "mmeloc/radar_driver/sim_truth.hpp"

#include <algorithm>
#include <cmath>

namespace mmeloc::radar_driver {

const char* to_string(PointLabelKind kind) {
  switch (kind) {
    case PointLabelKind::kDrone:
      return "drone";
    case PointLabelKind::kPropeller:
      return "propeller";
    case PointLabelKind::kMultipath:
      return "multipath";
    case PointLabelKind::kClutter:
      return "clutter";
    case PointLabelKind::kDistractor:
      return "distractor";
    case PointLabelKind::kOtherDrone:
      return "other_drone";
    case PointLabelKind::kNoise:
      return "noise";
  }
  return "?";
}

void label_points(std::span<const RadarPoint> points, std::span<const ScattererTruth> truth,
                  const LabelMatchScales& scales, std::vector<PointLabel>& labels) {
  labels.assign(points.size(), PointLabel{});
  const double period = 2.0 * scales.max_velocity_mps;
  const double gate2 = scales.gate * scales.gate;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const RadarPoint& p = points[i];
    Eigen::Vector3d u(p.x, p.y, p.z);
    const double norm = u.norm();
    u = norm > 0.0 ? Eigen::Vector3d(u / norm) : Eigen::Vector3d::UnitZ();
    double best_score = 0.0, best_d2 = 0.0;
    int best = -1;
    for (std::size_t j = 0; j < truth.size(); ++j) {
      const ScattererTruth& s = truth[j];
      const double a = scales.clutter_removed ? s.effective_amplitude : s.amplitude;
      if ((scales.clutter_removed && s.is_static) || !(a > 0.0)) continue;
      const double dr = (p.range - s.range_m) / scales.range_m;
      if (std::abs(dr) > scales.gate) continue;
      double d2 = dr * dr;
      if (!s.doppler_spread && period > 0.0) {
        double dv = p.doppler - s.radial_velocity_mps;
        dv -= period * std::round(dv / period);
        d2 += (dv / scales.velocity_mps) * (dv / scales.velocity_mps);
      }
      const double angle = std::acos(std::clamp(u.dot(s.direction_R), -1.0, 1.0));
      d2 += (angle / scales.angle_rad) * (angle / scales.angle_rad);
      if (d2 > gate2) continue;
      const double score = a * std::exp(-0.5 * d2);
      if (score > best_score) {
        best_score = score;
        best_d2 = d2;
        best = static_cast<int>(j);
      }
    }
    if (best >= 0) {
      const ScattererTruth& s = truth[static_cast<std::size_t>(best)];
      labels[i] = {s.kind, s.object_id, best, static_cast<float>(std::sqrt(best_d2))};
    }
  }
}

}  // namespace mmeloc::radar_driver
