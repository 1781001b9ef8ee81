#include "world_sim_params.hpp"

#include "mmeloc/config/reader.hpp"

namespace mmeloc::world_sim {

Params load_params(const std::string& file) {
  return config::load<Params>(file, 1, [](const config::Reader& r) {
    Params p;
    p.dds = dds::parse_node_dds_config(r);
    p.scenario_file = r.required<std::string>("scenario");
    if (r.has("seed")) p.seed = r.required<std::uint64_t>("seed");
    p.ground_truth_rate_hz = r.optional<double>("ground_truth_rate_hz", 200.0, {1.0, 10000.0}, "Hz");
    p.publish_imu = r.optional<bool>("publish_imu", true);
    p.pacing = app::parse_pacing(r);
    p.duration_s = r.optional<double>("duration_s", 0.0, {0.0, 86400.0}, "s");
    return p;
  });
}

}  // namespace mmeloc::world_sim
