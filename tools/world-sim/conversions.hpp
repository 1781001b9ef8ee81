#pragma once
// Scenario world types to their IDL messages (the only place the two meet).

#include "mmeloc/msg/GroundTruth.h"
#include "mmeloc/msg/ImuSample.h"
#include "mmeloc/scenario/imu.hpp"
#include "mmeloc/scenario/world.hpp"

#include <string>

namespace mmeloc::world_sim {

msg::GroundTruth to_msg(const scenario::GroundTruth& gt, const scenario::DroneState& drone,
                        const std::string& pad_id, std::uint64_t seq);
/// `q_WD` is the drone's attitude at the sample time, published as the flight controller's
/// attitude estimate would be.
msg::ImuSample to_msg(const scenario::ImuSample& imu, const Eigen::Quaterniond& q_WD,
                      const std::string& pad_id, std::uint64_t seq);

}  // namespace mmeloc::world_sim
