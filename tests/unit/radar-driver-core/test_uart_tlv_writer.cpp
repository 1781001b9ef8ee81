// The UART writer produces the sensor's packet form byte for byte, and a written run replays
// through the parser unchanged (a simulated run saved as a capture).
#include <gtest/gtest.h>

#include <cmath>

#include "mmeloc/radar_driver/uart_tlv_parser.hpp"
#include "mmeloc/radar_driver/uart_tlv_writer.hpp"
#include "mmeloc/test_support/radar_point.hpp"
#include "uart_bytes.hpp"

using namespace mmeloc::radar_driver;

namespace {

RadarPoint point(float x, float y, float z, float doppler, float snr, float noise) {
  RadarPoint p = mmeloc::test_support::radar_point(x, y, z, doppler);
  p.snr_db = snr;
  p.noise_db = noise;
  return p;
}

std::uint32_t u32_at(const std::vector<std::uint8_t>& b, std::size_t at) {
  return b[at] | (b[at + 1] << 8) | (b[at + 2] << 16) |
         (static_cast<std::uint32_t>(b[at + 3]) << 24);
}

}  // namespace

TEST(UartTlvWriter, GivenAFrameThenBytesEqualTheHandAssembledPacket) {
  // GIVEN a frame with two points in R and the same packet assembled field by field in S
  RadarFrame f;
  f.frame_number = 4711;
  f.platform = 0xA1843;
  f.sdk_version = 0x03050004;
  f.time_cpu_cycles = 123456789;
  f.points = {point(-1.0f, 0.5f, 2.0f, -0.25f, 18.1f, 85.2f),
              point(0.5f, -1.0f, 3.0f, 1.5f, -1.2f, 70.0f)};
  uart_test::Header h;
  h.frame_number = 4711;
  h.num_detected_obj = 2;
  const auto expected = uart_test::packet(
      h, {uart_test::points_tlv({{1.0f, 2.0f, 0.5f, -0.25f}, {-0.5f, 3.0f, -1.0f, 1.5f}}),
          uart_test::side_info_tlv({{181, 852}, {-12, 700}})});
  // WHEN written THEN byte-identical
  EXPECT_EQ(write_uart_packet(f), expected);
}

TEST(UartTlvWriter, GivenNoPointThenAnEmptyPointTlvAndNoSideInfo) {
  RadarFrame f;
  f.frame_number = 3;
  const auto b = write_uart_packet(f);
  ASSERT_EQ(b.size(), 64u);            // 40 + 8 -> padded to 64
  EXPECT_EQ(u32_at(b, 12), 64u);       // totalPacketLen
  EXPECT_EQ(u32_at(b, 16), 0xA1843u);  // default platform
  EXPECT_EQ(u32_at(b, 28), 0u);        // numDetectedObj
  EXPECT_EQ(u32_at(b, 32), 1u);        // numTLVs
  EXPECT_EQ(u32_at(b, 40), 1u);        // type 1 ...
  EXPECT_EQ(u32_at(b, 44), 0u);        // ... of length 0
  for (std::size_t i = 48; i < 64; ++i) EXPECT_EQ(b[i], 0u);
}

TEST(UartTlvWriter, GivenUnknownSnrThenZeroIsWrittenAndHugeValuesSaturate) {
  RadarFrame f;
  f.points = {point(1, 1, 1, 0, std::nanf(""), 1e9f)};
  const UartCapture c = parse_uart_capture(write_uart_packet(f));
  ASSERT_EQ(c.frames.size(), 1u);
  EXPECT_FLOAT_EQ(c.frames[0].points[0].snr_db, 0.0f);
  EXPECT_NEAR(c.frames[0].points[0].noise_db, 3276.7f, 1e-3);
}

TEST(UartTlvWriter, GivenASimulatedRunSavedAsCaptureThenTheParserReplaysItUnchanged) {
  // GIVEN 50 frames with varying points, some with profiles, stats and temperature
  std::vector<RadarFrame> run;
  std::vector<std::uint8_t> capture;
  for (std::uint32_t fn = 100; fn < 150; ++fn) {
    RadarFrame f;
    f.frame_number = fn;
    f.time_cpu_cycles = fn * 1000u;
    const int n = static_cast<int>(fn % 7);
    for (int k = 0; k < n; ++k) {
      f.points.push_back(point(0.1f * k - 0.2f, 0.05f * k, 1.0f + 0.3f * k, 0.2f * k - 0.5f,
                               10.0f + k + 0.3f, 60.0f - k));
    }
    if (fn % 5 == 0) f.range_profile_q9 = {100, 200, static_cast<std::uint16_t>(fn)};
    if (fn % 3 == 0) f.stats = RadarStats{1, 2, 3, 4, 5, 6};
    if (fn % 4 == 0) f.temperature = RadarTemperature{0, fn, {1, 2, 3, 4, 5, 6, 7, 8, 9, 10}};
    append_uart_packet(f, capture);
    run.push_back(f);
  }
  // WHEN replayed through the parser
  const UartCapture c = parse_uart_capture(capture);
  // THEN every frame comes back: positions exactly, SNR / noise to the 0.1 dB of the format
  EXPECT_TRUE(c.errors.empty());
  ASSERT_EQ(c.frames.size(), run.size());
  EXPECT_EQ(capture.size() % 32, 0u);
  for (std::size_t i = 0; i < run.size(); ++i) {
    const RadarFrame& in = run[i];
    const RadarFrame& out = c.frames[i];
    EXPECT_EQ(out.frame_number, in.frame_number);
    EXPECT_EQ(out.time_cpu_cycles, in.time_cpu_cycles);
    EXPECT_EQ(out.sdk_version, 0x03050004u);
    EXPECT_EQ(out.num_detected_obj, in.points.size());
    ASSERT_EQ(out.points.size(), in.points.size());
    for (std::size_t k = 0; k < in.points.size(); ++k) {
      EXPECT_EQ(out.points[k].x, in.points[k].x);
      EXPECT_EQ(out.points[k].y, in.points[k].y);
      EXPECT_EQ(out.points[k].z, in.points[k].z);
      EXPECT_EQ(out.points[k].doppler, in.points[k].doppler);
      EXPECT_NEAR(out.points[k].range, in.points[k].range, 1e-6);
      EXPECT_NEAR(out.points[k].snr_db, in.points[k].snr_db, 0.05 + 1e-5);
      EXPECT_NEAR(out.points[k].noise_db, in.points[k].noise_db, 0.05 + 1e-5);
    }
    EXPECT_EQ(out.range_profile_q9, in.range_profile_q9);
    EXPECT_EQ(out.stats.has_value(), in.stats.has_value());
    ASSERT_EQ(out.temperature.has_value(), in.temperature.has_value());
    if (in.temperature) {
      EXPECT_EQ(out.temperature->sensors_degc, in.temperature->sensors_degc);
    }
  }
}
