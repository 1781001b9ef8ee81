#pragma once
// The MAVLink messages flight-link speaks, from the common message set
// (mavlink.io/en/messages/common.html and minimal.xml for HEARTBEAT). For each: the message id
// and field list from the XML definition, the wire order (MAVLink 2 sorts the base fields by type
// size, largest first, stably; extension fields follow in XML order, unsorted), the payload
// lengths, and CRC_EXTRA. CRC_EXTRA is defined by mavlink.io/en/guide/serialization.html#crc_extra
// as the X.25 checksum of "<MESSAGE_NAME> " and, for every base field in wire order,
// "<type> <name> " (plus the array length byte for arrays), folded to 8 bits (low ^ high); the
// unit test recomputes every value from the field lists below, and the npm cross-check confirms
// them against an independent implementation.
//
// Byte offsets in each pack()/unpack() are the wire order:
//   HEARTBEAT (0)            custom_mode u32 @0, type u8 @4, autopilot @5, base_mode @6,
//                            system_status @7, mavlink_version @8            9 B, CRC_EXTRA 50
//   SCALED_IMU (26)          time_boot_ms u32 @0, xacc..zmag i16 @4..20; ext temperature i16 @22
//                            22 / 24 B, CRC_EXTRA 170
//   ATTITUDE (30)            time_boot_ms u32 @0, roll, pitch, yaw, rollspeed, pitchspeed,
//                            yawspeed f32 @4..24                              28 B, CRC_EXTRA 39
//   LOCAL_POSITION_NED (32)  time_boot_ms u32 @0, x, y, z, vx, vy, vz f32 @4..24
//                                                                             28 B, CRC_EXTRA 185
//   VISION_POSITION_ESTIMATE (102)  usec u64 @0, x, y, z, roll, pitch, yaw f32 @8..28;
//                            ext covariance f32[21] @32, reset_counter u8 @116
//                            32 / 117 B, CRC_EXTRA 158
//   HIGHRES_IMU (105)        time_usec u64 @0, xacc..zgyro, xmag..zmag, abs_pressure,
//                            diff_pressure, pressure_alt, temperature f32 @8..56,
//                            fields_updated u16 @60; ext id u8 @62        62 / 63 B, CRC_EXTRA 93
//   TIMESYNC (111)           tc1 i64 @0, ts1 i64 @8; ext target_system u8 @16,
//                            target_component u8 @17                      16 / 18 B, CRC_EXTRA 34
//   LANDING_TARGET (149)     time_usec u64 @0, angle_x, angle_y, distance, size_x, size_y f32
//                            @8..24, target_num u8 @28, frame u8 @29; ext x, y, z f32 @30..38,
//                            q f32[4] @42, type u8 @58, position_valid u8 @59
//                            30 / 60 B, CRC_EXTRA 200

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "mmeloc/flight_link/mavlink.hpp"

namespace mmeloc::flight_link {

// Enumeration values used here (common.xml / minimal.xml).
inline constexpr std::uint8_t kMavTypeQuadrotor = 2;            // MAV_TYPE_QUADROTOR
inline constexpr std::uint8_t kMavTypeGcs = 6;                  // MAV_TYPE_GCS
inline constexpr std::uint8_t kMavTypeHexarotor = 13;           // MAV_TYPE_HEXAROTOR
inline constexpr std::uint8_t kMavTypeOnboardController = 18;   // MAV_TYPE_ONBOARD_CONTROLLER
inline constexpr std::uint8_t kMavAutopilotPx4 = 12;            // MAV_AUTOPILOT_PX4
inline constexpr std::uint8_t kMavAutopilotInvalid = 8;         // MAV_AUTOPILOT_INVALID
inline constexpr std::uint8_t kMavStateActive = 4;              // MAV_STATE_ACTIVE
inline constexpr std::uint8_t kMavlinkVersion = 3;              // HEARTBEAT.mavlink_version
inline constexpr std::uint8_t kMavCompIdAutopilot1 = 1;         // MAV_COMP_ID_AUTOPILOT1
inline constexpr std::uint8_t kMavCompIdOnboardComputer = 191;  // MAV_COMP_ID_ONBOARD_COMPUTER
inline constexpr std::uint8_t kMavFrameLocalNed = 1;            // MAV_FRAME_LOCAL_NED
inline constexpr std::uint8_t kLandingTargetTypeVisionOther =
    3;  // LANDING_TARGET_TYPE_VISION_OTHER
/// HIGHRES_IMU_UPDATED_XACC | _YACC | _ZACC | _XGYRO | _YGYRO | _ZGYRO (bits 0..5).
inline constexpr std::uint16_t kHighresImuAccelGyro = 0x003F;

struct Heartbeat {
  static constexpr MessageInfo kInfo{0, 50, 9, 9, "HEARTBEAT"};
  std::uint32_t custom_mode = 0;
  std::uint8_t type = 0;
  std::uint8_t autopilot = 0;
  std::uint8_t base_mode = 0;
  std::uint8_t system_status = 0;
  std::uint8_t mavlink_version = kMavlinkVersion;
};

struct ScaledImu {
  static constexpr MessageInfo kInfo{26, 170, 22, 24, "SCALED_IMU"};
  std::uint32_t time_boot_ms = 0;                // [ms]
  std::int16_t xacc = 0, yacc = 0, zacc = 0;     // [mG] body FRD
  std::int16_t xgyro = 0, ygyro = 0, zgyro = 0;  // [mrad/s] body FRD
  std::int16_t xmag = 0, ymag = 0, zmag = 0;     // [mgauss]
  std::int16_t temperature = 0;                  // [cdegC] extension, 0 = not sent
};

struct Attitude {
  static constexpr MessageInfo kInfo{30, 39, 28, 28, "ATTITUDE"};
  std::uint32_t time_boot_ms = 0;                     // [ms]
  float roll = 0, pitch = 0, yaw = 0;                 // [rad] FRD body w.r.t. NED, ZYX Euler
  float rollspeed = 0, pitchspeed = 0, yawspeed = 0;  // [rad/s]
};

struct LocalPositionNed {
  static constexpr MessageInfo kInfo{32, 185, 28, 28, "LOCAL_POSITION_NED"};
  std::uint32_t time_boot_ms = 0;  // [ms]
  float x = 0, y = 0, z = 0;       // [m] local NED
  float vx = 0, vy = 0, vz = 0;    // [m/s] local NED
};

struct VisionPositionEstimate {
  static constexpr MessageInfo kInfo{102, 158, 32, 117, "VISION_POSITION_ESTIMATE"};
  std::uint64_t usec = 0;              // [us]
  float x = 0, y = 0, z = 0;           // [m] local NED
  float roll = 0, pitch = 0, yaw = 0;  // [rad]
  std::array<float, 21> covariance{};  // upper-right triangle of the 6x6 pose covariance
  std::uint8_t reset_counter = 0;
};

struct HighresImu {
  static constexpr MessageInfo kInfo{105, 93, 62, 63, "HIGHRES_IMU"};
  std::uint64_t time_usec = 0;                // [us]
  float xacc = 0, yacc = 0, zacc = 0;         // [m/s^2] body FRD
  float xgyro = 0, ygyro = 0, zgyro = 0;      // [rad/s] body FRD
  float xmag = 0, ymag = 0, zmag = 0;         // [gauss]
  float abs_pressure = 0, diff_pressure = 0;  // [hPa]
  float pressure_alt = 0;                     // [m]
  float temperature = 0;                      // [degC]
  std::uint16_t fields_updated = 0;           // HIGHRES_IMU_UPDATED_FLAGS
  std::uint8_t id = 0;                        // extension: IMU instance
};

struct Timesync {
  static constexpr MessageInfo kInfo{111, 34, 16, 18, "TIMESYNC"};
  std::int64_t tc1 = 0;  // [ns] 0 in a request
  std::int64_t ts1 = 0;  // [ns]
  std::uint8_t target_system = 0;
  std::uint8_t target_component = 0;
};

struct LandingTarget {
  static constexpr MessageInfo kInfo{149, 200, 30, 60, "LANDING_TARGET"};
  std::uint64_t time_usec = 0;     // [us]
  float angle_x = 0, angle_y = 0;  // [rad]
  float distance = 0;              // [m]
  float size_x = 0, size_y = 0;    // [rad]
  std::uint8_t target_num = 0;
  std::uint8_t frame = 0;           // MAV_FRAME
  float x = 0, y = 0, z = 0;        // [m] in `frame`
  std::array<float, 4> q{};         // w, x, y, z
  std::uint8_t type = 0;            // LANDING_TARGET_TYPE
  std::uint8_t position_valid = 0;  // 1: x, y, z, q, type valid
};

// Full-length payloads (the Encoder truncates); unpack() reads a zero-filled full-length payload.
void pack(const Heartbeat& m, std::span<std::uint8_t, Heartbeat::kInfo.full_len> p);
void pack(const ScaledImu& m, std::span<std::uint8_t, ScaledImu::kInfo.full_len> p);
void pack(const Attitude& m, std::span<std::uint8_t, Attitude::kInfo.full_len> p);
void pack(const LocalPositionNed& m, std::span<std::uint8_t, LocalPositionNed::kInfo.full_len> p);
void pack(const VisionPositionEstimate& m,
          std::span<std::uint8_t, VisionPositionEstimate::kInfo.full_len> p);
void pack(const HighresImu& m, std::span<std::uint8_t, HighresImu::kInfo.full_len> p);
void pack(const Timesync& m, std::span<std::uint8_t, Timesync::kInfo.full_len> p);
void pack(const LandingTarget& m, std::span<std::uint8_t, LandingTarget::kInfo.full_len> p);

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, Heartbeat& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, ScaledImu& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, Attitude& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, LocalPositionNed& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, VisionPositionEstimate& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, HighresImu& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, Timesync& m);
void unpack(std::span<const std::uint8_t, kMaxPayloadLen> p, LandingTarget& m);

/// Appends one frame of `m` to `out`; returns its length.
template <class Msg>
std::size_t encode(Encoder& encoder, const Msg& m, std::vector<std::uint8_t>& out) {
  std::array<std::uint8_t, Msg::kInfo.full_len> payload{};
  pack(m, std::span<std::uint8_t, Msg::kInfo.full_len>(payload));
  return encoder.encode(Msg::kInfo, payload, out);
}

/// Decodes `frame` as `Msg`; false if the frame is another message.
template <class Msg>
bool decode(const Frame& frame, Msg& m) {
  if (frame.msgid != Msg::kInfo.id) return false;
  unpack(std::span<const std::uint8_t, kMaxPayloadLen>(frame.payload), m);
  return true;
}

/// The messages above, by id (nullptr when unknown): the parser's lookup.
const MessageInfo* find_message(std::uint32_t id);
/// Every message above.
std::span<const MessageInfo> known_messages();

}  // namespace mmeloc::flight_link
