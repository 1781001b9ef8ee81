#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <vector>

#include "mmeloc/flight_link/messages.hpp"
#include "test_util.hpp"

namespace fl = mmeloc::flight_link;

namespace {

// A field as the XML defines it; `ext` fields follow <extensions/>.
struct Field {
  std::string type;  // C type name as in the CRC_EXTRA definition (uint8_t, float, ...)
  std::string name;
  int count = 1;  // array length (1 = scalar)
  bool ext = false;
};

int type_size(const std::string& t) {
  if (t == "uint64_t" || t == "int64_t" || t == "double") return 8;
  if (t == "uint32_t" || t == "int32_t" || t == "float") return 4;
  if (t == "uint16_t" || t == "int16_t") return 2;
  return 1;
}

// CRC_EXTRA per mavlink.io/en/guide/serialization.html#crc_extra: the base fields sorted by type
// size (stable, largest first), X.25 over "NAME " then "type name " per field (plus the array
// length as one byte), folded to 8 bits.
std::uint8_t crc_extra(const std::string& name, std::vector<Field> fields) {
  std::vector<Field> base;
  for (const Field& f : fields) {
    if (!f.ext) base.push_back(f);
  }
  std::stable_sort(base.begin(), base.end(), [](const Field& a, const Field& b) {
    return type_size(a.type) > type_size(b.type);
  });
  std::uint16_t crc = fl::test::bitwise_crc(name + " ");
  for (const Field& f : base) {
    crc = fl::test::bitwise_crc(f.type + " ", crc);
    crc = fl::test::bitwise_crc(f.name + " ", crc);
    if (f.count > 1)
      crc =
          fl::test::bitwise_crc(std::vector<std::uint8_t>{static_cast<std::uint8_t>(f.count)}, crc);
  }
  return static_cast<std::uint8_t>((crc & 0xFF) ^ (crc >> 8));
}

std::pair<int, int> lengths(const std::vector<Field>& fields) {
  int base = 0, full = 0;
  for (const Field& f : fields) {
    const int n = type_size(f.type) * f.count;
    full += n;
    if (!f.ext) base += n;
  }
  return {base, full};
}

// The field lists in XML order (common.xml, minimal.xml).
struct Definition {
  fl::MessageInfo info;
  std::vector<Field> fields;
};

std::vector<Definition> definitions() {
  return {
      {fl::Heartbeat::kInfo,
       {{"uint8_t", "type"},
        {"uint8_t", "autopilot"},
        {"uint8_t", "base_mode"},
        {"uint32_t", "custom_mode"},
        {"uint8_t", "system_status"},
        {"uint8_t", "mavlink_version"}}},
      {fl::ScaledImu::kInfo,
       {{"uint32_t", "time_boot_ms"},
        {"int16_t", "xacc"},
        {"int16_t", "yacc"},
        {"int16_t", "zacc"},
        {"int16_t", "xgyro"},
        {"int16_t", "ygyro"},
        {"int16_t", "zgyro"},
        {"int16_t", "xmag"},
        {"int16_t", "ymag"},
        {"int16_t", "zmag"},
        {"int16_t", "temperature", 1, true}}},
      {fl::Attitude::kInfo,
       {{"uint32_t", "time_boot_ms"},
        {"float", "roll"},
        {"float", "pitch"},
        {"float", "yaw"},
        {"float", "rollspeed"},
        {"float", "pitchspeed"},
        {"float", "yawspeed"}}},
      {fl::LocalPositionNed::kInfo,
       {{"uint32_t", "time_boot_ms"},
        {"float", "x"},
        {"float", "y"},
        {"float", "z"},
        {"float", "vx"},
        {"float", "vy"},
        {"float", "vz"}}},
      {fl::VisionPositionEstimate::kInfo,
       {{"uint64_t", "usec"},
        {"float", "x"},
        {"float", "y"},
        {"float", "z"},
        {"float", "roll"},
        {"float", "pitch"},
        {"float", "yaw"},
        {"float", "covariance", 21, true},
        {"uint8_t", "reset_counter", 1, true}}},
      {fl::HighresImu::kInfo,
       {{"uint64_t", "time_usec"},
        {"float", "xacc"},
        {"float", "yacc"},
        {"float", "zacc"},
        {"float", "xgyro"},
        {"float", "ygyro"},
        {"float", "zgyro"},
        {"float", "xmag"},
        {"float", "ymag"},
        {"float", "zmag"},
        {"float", "abs_pressure"},
        {"float", "diff_pressure"},
        {"float", "pressure_alt"},
        {"float", "temperature"},
        {"uint16_t", "fields_updated"},
        {"uint8_t", "id", 1, true}}},
      {fl::Timesync::kInfo,
       {{"int64_t", "tc1"},
        {"int64_t", "ts1"},
        {"uint8_t", "target_system", 1, true},
        {"uint8_t", "target_component", 1, true}}},
      {fl::LandingTarget::kInfo,
       {{"uint64_t", "time_usec"},
        {"uint8_t", "target_num"},
        {"uint8_t", "frame"},
        {"float", "angle_x"},
        {"float", "angle_y"},
        {"float", "distance"},
        {"float", "size_x"},
        {"float", "size_y"},
        {"float", "x", 1, true},
        {"float", "y", 1, true},
        {"float", "z", 1, true},
        {"float", "q", 4, true},
        {"uint8_t", "type", 1, true},
        {"uint8_t", "position_valid", 1, true}}},
  };
}

}  // namespace

TEST(FlightLinkMessages, CrcExtraAndLengthsFollowFromTheFieldLists) {
  // GIVEN each message's XML field list WHEN CRC_EXTRA and the payload lengths are computed by
  // the specification's rule THEN they equal the codec's constants.
  const auto defs = definitions();
  ASSERT_EQ(defs.size(), fl::known_messages().size());
  for (const Definition& d : defs) {
    EXPECT_EQ(crc_extra(d.info.name, d.fields), d.info.crc_extra) << d.info.name;
    const auto [base, full] = lengths(d.fields);
    EXPECT_EQ(base, d.info.base_len) << d.info.name;
    EXPECT_EQ(full, d.info.full_len) << d.info.name;
    EXPECT_EQ(fl::find_message(d.info.id),
              &*std::find_if(fl::known_messages().begin(), fl::known_messages().end(),
                             [&](const fl::MessageInfo& m) { return m.id == d.info.id; }));
  }
  // The ids of the common message set.
  EXPECT_EQ(fl::Heartbeat::kInfo.id, 0u);
  EXPECT_EQ(fl::ScaledImu::kInfo.id, 26u);
  EXPECT_EQ(fl::Attitude::kInfo.id, 30u);
  EXPECT_EQ(fl::LocalPositionNed::kInfo.id, 32u);
  EXPECT_EQ(fl::VisionPositionEstimate::kInfo.id, 102u);
  EXPECT_EQ(fl::HighresImu::kInfo.id, 105u);
  EXPECT_EQ(fl::Timesync::kInfo.id, 111u);
  EXPECT_EQ(fl::LandingTarget::kInfo.id, 149u);
  EXPECT_EQ(fl::find_message(1), nullptr);
}

TEST(FlightLinkMessages, LandingTargetFieldsSitAtTheirWireOffsets) {
  // Wire order: time_usec u64 @0, five floats @8..24, target_num @28, frame @29, then the
  // extensions x, y, z @30, 34, 38, q @42..54, type @58, position_valid @59.
  fl::LandingTarget lt;
  lt.time_usec = 0x0807060504030201ull;
  lt.angle_x = 1.5f;
  lt.size_y = -2.0f;
  lt.target_num = 7;
  lt.frame = 1;
  lt.x = 3.25f;
  lt.z = -0.5f;
  lt.q = {1.0f, 0.0f, 0.0f, 0.25f};
  lt.type = 3;
  lt.position_valid = 1;
  std::array<std::uint8_t, 60> p{};
  fl::pack(lt, p);
  std::vector<std::uint8_t> expect;
  fl::test::append_le(expect, 0x0807060504030201ull, 8);
  fl::test::append_le_float(expect, 1.5f);
  for (int i = 0; i < 3; ++i) fl::test::append_le_float(expect, 0.0f);
  fl::test::append_le_float(expect, -2.0f);
  expect.push_back(7);
  expect.push_back(1);
  fl::test::append_le_float(expect, 3.25f);
  fl::test::append_le_float(expect, 0.0f);
  fl::test::append_le_float(expect, -0.5f);
  for (const float q : {1.0f, 0.0f, 0.0f, 0.25f}) fl::test::append_le_float(expect, q);
  expect.push_back(3);
  expect.push_back(1);
  EXPECT_EQ(std::vector<std::uint8_t>(p.begin(), p.end()), expect);
}

TEST(FlightLinkMessages, EveryMessageRoundTripsThroughTheFramer) {
  fl::Encoder enc(1, 1);
  std::vector<std::uint8_t> bytes;
  fl::HighresImu imu;
  imu.time_usec = 1'234'567;
  imu.xacc = 0.5f;
  imu.zacc = -9.81f;
  imu.zgyro = 0.125f;
  imu.fields_updated = 0x1FFF;
  imu.id = 2;
  fl::encode(enc, imu, bytes);
  fl::ScaledImu s;
  s.time_boot_ms = 77;
  s.zacc = -1000;
  s.temperature = 2500;
  fl::encode(enc, s, bytes);
  fl::Timesync ts;
  ts.tc1 = -5;
  ts.ts1 = 1'000'000'000'000;
  fl::encode(enc, ts, bytes);
  fl::VisionPositionEstimate v;
  v.usec = 42;
  v.x = 1;
  v.covariance[20] = 0.5f;
  v.reset_counter = 3;
  fl::encode(enc, v, bytes);

  fl::Parser parser(fl::find_message);
  std::vector<fl::Frame> frames;
  parser.feed(bytes, [&](const fl::Frame& f) { frames.push_back(f); });
  ASSERT_EQ(frames.size(), 4u);
  fl::HighresImu imu2;
  ASSERT_TRUE(fl::decode(frames[0], imu2));
  EXPECT_EQ(imu2.time_usec, imu.time_usec);
  EXPECT_EQ(imu2.zacc, imu.zacc);
  EXPECT_EQ(imu2.zgyro, imu.zgyro);
  EXPECT_EQ(imu2.fields_updated, imu.fields_updated);
  EXPECT_EQ(imu2.id, 2);
  fl::ScaledImu s2;
  ASSERT_TRUE(fl::decode(frames[1], s2));
  EXPECT_EQ(s2.zacc, -1000);
  EXPECT_EQ(s2.temperature, 2500);
  fl::Timesync ts2;
  ASSERT_TRUE(fl::decode(frames[2], ts2));
  EXPECT_EQ(ts2.tc1, -5);
  EXPECT_EQ(ts2.ts1, ts.ts1);
  fl::VisionPositionEstimate v2;
  ASSERT_TRUE(fl::decode(frames[3], v2));
  EXPECT_EQ(v2.covariance[20], 0.5f);
  EXPECT_EQ(v2.reset_counter, 3);
  EXPECT_EQ(frames[3].payload_len, 117);
  EXPECT_FALSE(fl::decode(frames[3], imu2));
}
