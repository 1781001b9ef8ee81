#pragma once
// DDS topic names of mmE-Loc (table with types, publishers, subscribers and QoS: docs/topics.md).
// One name per topic for all pads: pads are told apart by partition (pad.<id>), not by topic.

#include <array>
#include <string_view>

namespace mmeloc::dds::topics {

inline constexpr std::string_view kEvents = "mmeloc/events";  // EventPacket
inline constexpr std::string_view kRadar = "mmeloc/radar";    // RadarScan
inline constexpr std::string_view kImu = "mmeloc/imu";        // ImuSample
inline constexpr std::string_view kDroneMeasurement =
    "mmeloc/drone_measurement";                                              // DroneMeasurement
inline constexpr std::string_view kObjectTracks = "mmeloc/object_tracks";    // ObjectTrackArray
inline constexpr std::string_view kDroneLocation = "mmeloc/drone_location";  // DroneLocation
inline constexpr std::string_view kGroundTruth = "mmeloc/ground_truth";      // GroundTruth
inline constexpr std::string_view kHealth = "mmeloc/health";                 // ServiceHealth

inline constexpr std::array kAll{kEvents,       kRadar,         kImu,         kDroneMeasurement,
                                 kObjectTracks, kDroneLocation, kGroundTruth, kHealth};

}  // namespace mmeloc::dds::topics
