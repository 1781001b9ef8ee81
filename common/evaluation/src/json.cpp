#include "mmeloc/evaluation/json.hpp"

namespace mmeloc::evaluation {

nlohmann::json to_json(const ErrorStats& s) {
  auto vec = [](const Eigen::Vector3d& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); };
  return {{"count", s.count},
          {"mean_error_m", s.mean},
          {"median_error_m", s.median},
          {"p90_error_m", s.p90},
          {"max_error_m", s.max},
          {"rmse_m", s.rmse},
          {"mean_abs_error_axis_m", vec(s.mean_abs_axis)},
          {"rmse_axis_m", vec(s.rmse_axis)}};
}

}  // namespace mmeloc::evaluation
