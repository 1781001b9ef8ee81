#include "mmeloc/flight_link/messages.hpp"

#include <bit>
#include <cstring>

namespace mmeloc::flight_link {

namespace {

// Little-endian field access at a byte offset (the wire is little-endian whatever the host).
template <class T>
void put(std::uint8_t* p, std::size_t offset, T value) {
  using U = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  const U u = std::bit_cast<U>(value);
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    p[offset + i] = static_cast<std::uint8_t>((u >> (8 * i)) & 0xFF);
  }
}

template <class T>
T get(const std::uint8_t* p, std::size_t offset) {
  using U = std::conditional_t<
      sizeof(T) == 1, std::uint8_t,
      std::conditional_t<sizeof(T) == 2, std::uint16_t,
                         std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>>>;
  U u = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) {
    u = static_cast<U>(u | static_cast<U>(static_cast<U>(p[offset + i]) << (8 * i)));
  }
  return std::bit_cast<T>(u);
}

constexpr std::array kKnown{Heartbeat::kInfo,
                            ScaledImu::kInfo,
                            Attitude::kInfo,
                            LocalPositionNed::kInfo,
                            VisionPositionEstimate::kInfo,
                            HighresImu::kInfo,
                            Timesync::kInfo,
                            LandingTarget::kInfo};

}  // namespace

void pack(const Heartbeat& m, std::span<std::uint8_t, Heartbeat::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.custom_mode);
  put(p, 4, m.type);
  put(p, 5, m.autopilot);
  put(p, 6, m.base_mode);
  put(p, 7, m.system_status);
  put(p, 8, m.mavlink_version);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, Heartbeat& m) {
  const std::uint8_t* p = s.data();
  m.custom_mode = get<std::uint32_t>(p, 0);
  m.type = get<std::uint8_t>(p, 4);
  m.autopilot = get<std::uint8_t>(p, 5);
  m.base_mode = get<std::uint8_t>(p, 6);
  m.system_status = get<std::uint8_t>(p, 7);
  m.mavlink_version = get<std::uint8_t>(p, 8);
}

void pack(const ScaledImu& m, std::span<std::uint8_t, ScaledImu::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.time_boot_ms);
  put(p, 4, m.xacc);
  put(p, 6, m.yacc);
  put(p, 8, m.zacc);
  put(p, 10, m.xgyro);
  put(p, 12, m.ygyro);
  put(p, 14, m.zgyro);
  put(p, 16, m.xmag);
  put(p, 18, m.ymag);
  put(p, 20, m.zmag);
  put(p, 22, m.temperature);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, ScaledImu& m) {
  const std::uint8_t* p = s.data();
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.xacc = get<std::int16_t>(p, 4);
  m.yacc = get<std::int16_t>(p, 6);
  m.zacc = get<std::int16_t>(p, 8);
  m.xgyro = get<std::int16_t>(p, 10);
  m.ygyro = get<std::int16_t>(p, 12);
  m.zgyro = get<std::int16_t>(p, 14);
  m.xmag = get<std::int16_t>(p, 16);
  m.ymag = get<std::int16_t>(p, 18);
  m.zmag = get<std::int16_t>(p, 20);
  m.temperature = get<std::int16_t>(p, 22);
}

void pack(const Attitude& m, std::span<std::uint8_t, Attitude::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.time_boot_ms);
  put(p, 4, m.roll);
  put(p, 8, m.pitch);
  put(p, 12, m.yaw);
  put(p, 16, m.rollspeed);
  put(p, 20, m.pitchspeed);
  put(p, 24, m.yawspeed);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, Attitude& m) {
  const std::uint8_t* p = s.data();
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.roll = get<float>(p, 4);
  m.pitch = get<float>(p, 8);
  m.yaw = get<float>(p, 12);
  m.rollspeed = get<float>(p, 16);
  m.pitchspeed = get<float>(p, 20);
  m.yawspeed = get<float>(p, 24);
}

void pack(const LocalPositionNed& m, std::span<std::uint8_t, LocalPositionNed::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.time_boot_ms);
  put(p, 4, m.x);
  put(p, 8, m.y);
  put(p, 12, m.z);
  put(p, 16, m.vx);
  put(p, 20, m.vy);
  put(p, 24, m.vz);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, LocalPositionNed& m) {
  const std::uint8_t* p = s.data();
  m.time_boot_ms = get<std::uint32_t>(p, 0);
  m.x = get<float>(p, 4);
  m.y = get<float>(p, 8);
  m.z = get<float>(p, 12);
  m.vx = get<float>(p, 16);
  m.vy = get<float>(p, 20);
  m.vz = get<float>(p, 24);
}

void pack(const VisionPositionEstimate& m,
          std::span<std::uint8_t, VisionPositionEstimate::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.usec);
  put(p, 8, m.x);
  put(p, 12, m.y);
  put(p, 16, m.z);
  put(p, 20, m.roll);
  put(p, 24, m.pitch);
  put(p, 28, m.yaw);
  for (std::size_t i = 0; i < m.covariance.size(); ++i) put(p, 32 + 4 * i, m.covariance[i]);
  put(p, 116, m.reset_counter);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, VisionPositionEstimate& m) {
  const std::uint8_t* p = s.data();
  m.usec = get<std::uint64_t>(p, 0);
  m.x = get<float>(p, 8);
  m.y = get<float>(p, 12);
  m.z = get<float>(p, 16);
  m.roll = get<float>(p, 20);
  m.pitch = get<float>(p, 24);
  m.yaw = get<float>(p, 28);
  for (std::size_t i = 0; i < m.covariance.size(); ++i) m.covariance[i] = get<float>(p, 32 + 4 * i);
  m.reset_counter = get<std::uint8_t>(p, 116);
}

void pack(const HighresImu& m, std::span<std::uint8_t, HighresImu::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.time_usec);
  put(p, 8, m.xacc);
  put(p, 12, m.yacc);
  put(p, 16, m.zacc);
  put(p, 20, m.xgyro);
  put(p, 24, m.ygyro);
  put(p, 28, m.zgyro);
  put(p, 32, m.xmag);
  put(p, 36, m.ymag);
  put(p, 40, m.zmag);
  put(p, 44, m.abs_pressure);
  put(p, 48, m.diff_pressure);
  put(p, 52, m.pressure_alt);
  put(p, 56, m.temperature);
  put(p, 60, m.fields_updated);
  put(p, 62, m.id);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, HighresImu& m) {
  const std::uint8_t* p = s.data();
  m.time_usec = get<std::uint64_t>(p, 0);
  m.xacc = get<float>(p, 8);
  m.yacc = get<float>(p, 12);
  m.zacc = get<float>(p, 16);
  m.xgyro = get<float>(p, 20);
  m.ygyro = get<float>(p, 24);
  m.zgyro = get<float>(p, 28);
  m.xmag = get<float>(p, 32);
  m.ymag = get<float>(p, 36);
  m.zmag = get<float>(p, 40);
  m.abs_pressure = get<float>(p, 44);
  m.diff_pressure = get<float>(p, 48);
  m.pressure_alt = get<float>(p, 52);
  m.temperature = get<float>(p, 56);
  m.fields_updated = get<std::uint16_t>(p, 60);
  m.id = get<std::uint8_t>(p, 62);
}

void pack(const Timesync& m, std::span<std::uint8_t, Timesync::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.tc1);
  put(p, 8, m.ts1);
  put(p, 16, m.target_system);
  put(p, 17, m.target_component);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, Timesync& m) {
  const std::uint8_t* p = s.data();
  m.tc1 = get<std::int64_t>(p, 0);
  m.ts1 = get<std::int64_t>(p, 8);
  m.target_system = get<std::uint8_t>(p, 16);
  m.target_component = get<std::uint8_t>(p, 17);
}

void pack(const LandingTarget& m, std::span<std::uint8_t, LandingTarget::kInfo.full_len> s) {
  std::uint8_t* p = s.data();
  put(p, 0, m.time_usec);
  put(p, 8, m.angle_x);
  put(p, 12, m.angle_y);
  put(p, 16, m.distance);
  put(p, 20, m.size_x);
  put(p, 24, m.size_y);
  put(p, 28, m.target_num);
  put(p, 29, m.frame);
  put(p, 30, m.x);
  put(p, 34, m.y);
  put(p, 38, m.z);
  for (std::size_t i = 0; i < 4; ++i) put(p, 42 + 4 * i, m.q[i]);
  put(p, 58, m.type);
  put(p, 59, m.position_valid);
}

void unpack(std::span<const std::uint8_t, kMaxPayloadLen> s, LandingTarget& m) {
  const std::uint8_t* p = s.data();
  m.time_usec = get<std::uint64_t>(p, 0);
  m.angle_x = get<float>(p, 8);
  m.angle_y = get<float>(p, 12);
  m.distance = get<float>(p, 16);
  m.size_x = get<float>(p, 20);
  m.size_y = get<float>(p, 24);
  m.target_num = get<std::uint8_t>(p, 28);
  m.frame = get<std::uint8_t>(p, 29);
  m.x = get<float>(p, 30);
  m.y = get<float>(p, 34);
  m.z = get<float>(p, 38);
  for (std::size_t i = 0; i < 4; ++i) m.q[i] = get<float>(p, 42 + 4 * i);
  m.type = get<std::uint8_t>(p, 58);
  m.position_valid = get<std::uint8_t>(p, 59);
}

const MessageInfo* find_message(std::uint32_t id) {
  for (const MessageInfo& info : kKnown) {
    if (info.id == id) return &info;
  }
  return nullptr;
}

std::span<const MessageInfo> known_messages() { return kKnown; }

}  // namespace mmeloc::flight_link
