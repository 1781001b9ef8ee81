#pragma once
// Names of the QoS profiles in config/qos/mmeloc_qos.xml. Code chooses QoS only by these names; a
// unit test loads the shipped file and checks that every name listed here exists in it.

#include <array>
#include <string_view>

namespace mmeloc::dds::profiles {

// Participants (<participant profile_name=...>).
/// Shared memory (large segment) + UDPv4 on all interfaces: the airport deployment.
inline constexpr std::string_view kParticipant = "mmeloc_participant";
/// Shared memory + UDPv4 on the loopback interface only: one host, and the tests.
inline constexpr std::string_view kParticipantLocal = "mmeloc_participant_local";

// Writers (<data_writer profile_name=...>) and the readers that match them
// (<data_reader profile_name=...>, same name).
/// Small sensor samples (RadarScan, ImuSample): best effort, keep last few, synchronous.
inline constexpr std::string_view kSensorStream = "sensor_stream";
/// Large sensor samples (EventPacket, up to ~1 MB at 1 kHz): reliable, keep last 100 (~100 ms),
/// synchronous, bounded max_blocking_time (a slow reader loses the oldest packets, never stalls
/// the driver). bench/event-driver-dds measured why: keep last 4 + asynchronous lost 3-18 %.
inline constexpr std::string_view kSensorStreamLarge = "sensor_stream_large";
/// Estimates (DroneMeasurement, ObjectTrackArray, DroneLocation, GroundTruth): reliable, keep last
/// few, 100 ms deadline, automatic liveliness.
inline constexpr std::string_view kEstimate = "estimate";
/// ServiceHealth: reliable, keep last 1 per instance, transient local.
inline constexpr std::string_view kHealth = "health";

// Readers only.
/// Recorder on reliable topics (estimates, health): reliable, keep all, bounded queue.
inline constexpr std::string_view kRecorderReader = "recorder_reader";
/// Recorder on best-effort sensor topics (a reliable reader would not match a best-effort writer):
/// best effort, keep all, bounded queue.
inline constexpr std::string_view kRecorderSensorReader = "recorder_sensor_reader";

inline constexpr std::array kParticipantProfiles{kParticipant, kParticipantLocal};
inline constexpr std::array kWriterProfiles{kSensorStream, kSensorStreamLarge, kEstimate, kHealth};
inline constexpr std::array kReaderProfiles{
    kSensorStream, kSensorStreamLarge, kEstimate, kHealth, kRecorderReader, kRecorderSensorReader};

}  // namespace mmeloc::dds::profiles
