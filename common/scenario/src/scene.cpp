#include "mmeloc/scenario/scene.hpp"

#include <algorithm>
#include <limits>

namespace mmeloc::scenario {

std::string_view to_string(Environment environment) {
  return environment == Environment::kIndoor ? "indoor" : "outdoor";
}

double Scene::overhead_limit_m() const {
  double limit = std::numeric_limits<double>::infinity();
  if (ceiling_mesh) limit = ceiling_mesh->height_m;
  if (const Plane* ceiling = find_plane("ceiling")) limit = std::min(limit, ceiling->point_W.z());
  return limit;
}

const Plane* Scene::find_plane(std::string_view name) const {
  for (const auto& p : planes) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

}  // namespace mmeloc::scenario
