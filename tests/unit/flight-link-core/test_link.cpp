#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "mmeloc/flight_link/link.hpp"

namespace fl = mmeloc::flight_link;
using Bytes = std::vector<std::uint8_t>;
using Eigen::Vector3d;

namespace {

constexpr std::int64_t kMs = 1'000'000;

fl::Params params() {
  fl::Params p;
  p.clock = fl::ClockMode::FcBoot;
  p.heading_W_x_deg = 90.0;  // W = ENU
  p.landing_target_max_rate_hz = 150.0;
  return p;
}

// Frames from the simulated autopilot (system 1, component 1).
struct Fc {
  fl::Encoder enc{1, 1};
  Bytes bytes;
  template <class M>
  Fc& add(const M& m) {
    fl::encode(enc, m, bytes);
    return *this;
  }
};

std::vector<fl::Frame> parse(const Bytes& bytes) {
  fl::Parser p(fl::find_message);
  std::vector<fl::Frame> out;
  p.feed(bytes, [&](const fl::Frame& f) { out.push_back(f); });
  return out;
}

fl::LocalPositionNed local_position(std::uint32_t t_ms, float x, float y, float z) {
  fl::LocalPositionNed m;
  m.time_boot_ms = t_ms;
  m.x = x;
  m.y = y;
  m.z = z;
  return m;
}

}  // namespace

TEST(FlightLinkCore, HighresImuAndAttitudeBecomeAnImuReadingInBodyFrameD) {
  // GIVEN HIGHRES_IMU in FRD: specific force (0.1, 0.2, -9.8) m/s^2, rates (0.01, 0.02, 0.03)
  // rad/s, after an ATTITUDE with yaw 90 deg (nose east) WHEN received THEN D (FLU) reads
  // (0.1, -0.2, 9.8) and (0.01, -0.02, -0.03), and q_WD maps forward to east (W = ENU).
  fl::FlightLink link(params());
  fl::Attitude att;
  att.time_boot_ms = 1000;
  att.yaw = static_cast<float>(std::numbers::pi / 2);
  fl::HighresImu imu;
  imu.time_usec = 1'002'500;
  imu.xacc = 0.1f;
  imu.yacc = 0.2f;
  imu.zacc = -9.8f;
  imu.xgyro = 0.01f;
  imu.ygyro = 0.02f;
  imu.zgyro = 0.03f;
  imu.fields_updated = fl::kHighresImuAccelGyro;
  Fc fc;
  fc.add(att).add(imu);
  std::vector<fl::ImuReading> got;
  link.receive(fc.bytes, 0, true, [&](const fl::ImuReading& r) { got.push_back(r); });
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].stamp_ns, 1'002'500'000);
  EXPECT_NEAR((got[0].accel_D - Vector3d(0.1, -0.2, 9.8)).norm(), 0, 1e-6);
  EXPECT_NEAR((got[0].gyro_D - Vector3d(0.01, -0.02, -0.03)).norm(), 0, 1e-7);
  ASSERT_TRUE(got[0].orientation_valid);
  EXPECT_NEAR((got[0].q_WD * Vector3d::UnitX() - Vector3d(1, 0, 0)).norm(), 0, 1e-6);
  EXPECT_EQ(link.counters().highres_imu_in, 1u);
}

TEST(FlightLinkCore, ScaledImuUnitsAndAutoSourcePrefersHighres) {
  fl::FlightLink link(params());
  fl::ScaledImu s;
  s.time_boot_ms = 20;
  s.zacc = -1000;  // [mG] = 1 g along FRD -z: up
  s.xgyro = 500;   // [mrad/s]
  Fc fc;
  fc.add(s);
  std::vector<fl::ImuReading> got;
  auto cb = [&](const fl::ImuReading& r) { got.push_back(r); };
  link.receive(fc.bytes, 0, true, cb);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].stamp_ns, 20 * kMs);
  EXPECT_NEAR(got[0].accel_D.z(), 9.80665, 1e-9);
  EXPECT_NEAR(got[0].gyro_D.x(), 0.5, 1e-12);
  EXPECT_FALSE(got[0].orientation_valid);  // no ATTITUDE yet
  // Once HIGHRES_IMU arrives, SCALED_IMU is ignored.
  fl::HighresImu h;
  h.time_usec = 30'000;
  h.fields_updated = 0xFFFF;
  Fc fc2;
  fc2.add(h).add(s);
  link.receive(fc2.bytes, 0, true, cb);
  EXPECT_EQ(got.size(), 2u);
  EXPECT_EQ(link.counters().imu_ignored, 1u);
}

TEST(FlightLinkCore, LandingTargetCarriesThePadPositionInLocalNed) {
  // GIVEN the vehicle's local position 3 m up at (10 N, 5 E) and a fix 1 m east, 2 m north,
  // 3 m above the pad WHEN sent THEN one LANDING_TARGET with position_valid 1, MAV_FRAME_LOCAL_NED
  // and (x, y, z) = (8, 4, 0): the pad in the vehicle's local frame.
  fl::FlightLink link(params());
  Fc fc;
  fc.add(local_position(1000, 10, 5, -3)).add(local_position(1020, 10, 5, -3));
  link.receive(fc.bytes, 0, true, [](const fl::ImuReading&) {});
  fl::LocationFix fix;
  fix.stamp_ns = 1010 * kMs;
  fix.p_W = {1, 2, 3};
  fix.usable = true;
  Bytes out;
  EXPECT_EQ(link.on_fix(fix, 0, out), 1);
  const auto frames = parse(out);
  ASSERT_EQ(frames.size(), 1u);
  EXPECT_EQ(frames[0].sysid, 1);
  EXPECT_EQ(frames[0].compid, 191);
  fl::LandingTarget lt;
  ASSERT_TRUE(fl::decode(frames[0], lt));
  EXPECT_EQ(lt.position_valid, 1);
  EXPECT_EQ(lt.frame, 1);  // MAV_FRAME_LOCAL_NED
  EXPECT_EQ(lt.type, 3);   // LANDING_TARGET_TYPE_VISION_OTHER
  EXPECT_FLOAT_EQ(lt.x, 8.0f);
  EXPECT_FLOAT_EQ(lt.y, 4.0f);
  EXPECT_FLOAT_EQ(lt.z, 0.0f);
  EXPECT_EQ(lt.q[0], 1.0f);
  EXPECT_EQ(lt.time_usec, 1'010'000u);
  EXPECT_FLOAT_EQ(lt.distance, static_cast<float>(std::sqrt(14.0)));
}

TEST(FlightLinkCore, FixesAreRateLimitedAndUnusableOrUnplaceableOnesNotSent) {
  fl::FlightLink link(params());
  fl::LocationFix fix;
  fix.stamp_ns = 1000 * kMs;
  fix.p_W = {0, 0, 2};
  fix.usable = true;
  Bytes out;
  EXPECT_EQ(link.on_fix(fix, 0, out), 0);  // no local position yet
  EXPECT_EQ(link.counters().fixes_no_local_position, 1u);
  Fc fc;
  fc.add(local_position(1000, 0, 0, -2));
  link.receive(fc.bytes, 0, true, [](const fl::ImuReading&) {});
  EXPECT_EQ(link.on_fix(fix, 0, out), 1);
  EXPECT_EQ(link.on_fix(fix, 2 * kMs, out), 0);  // 2 ms later: above 150 Hz
  EXPECT_EQ(link.counters().fixes_rate_limited, 1u);
  EXPECT_EQ(link.on_fix(fix, 7 * kMs, out), 1);  // 7 ms later: below 150 Hz (6.67 ms)
  fix.usable = false;
  EXPECT_EQ(link.on_fix(fix, 100 * kMs, out), 0);
  EXPECT_EQ(link.counters().fixes_unusable, 1u);
  EXPECT_EQ(link.counters().landing_targets_out, 2u);
}

TEST(FlightLinkCore, VisionPositionEstimateIsTheFixInPadCentredNed) {
  fl::Params p = params();
  p.send_vision_position = true;
  fl::FlightLink link(p);
  Fc fc;
  fc.add(local_position(1000, 0, 0, -2));
  link.receive(fc.bytes, 0, true, [](const fl::ImuReading&) {});
  fl::LocationFix fix;
  fix.stamp_ns = 1000 * kMs;
  fix.p_W = {1, 2, 3};  // 1 m east, 2 m north, 3 m up
  fix.covariance_W = Eigen::Vector3d(0.01, 0.04, 0.09).asDiagonal();
  fix.usable = true;
  Bytes out;
  EXPECT_EQ(link.on_fix(fix, 0, out), 2);
  const auto frames = parse(out);
  ASSERT_EQ(frames.size(), 2u);
  fl::VisionPositionEstimate v;
  ASSERT_TRUE(fl::decode(frames[1], v));
  EXPECT_FLOAT_EQ(v.x, 2.0f);
  EXPECT_FLOAT_EQ(v.y, 1.0f);
  EXPECT_FLOAT_EQ(v.z, -3.0f);
  EXPECT_FLOAT_EQ(v.covariance[0], 0.04f);  // north variance = W's y variance
  EXPECT_FLOAT_EQ(v.covariance[6], 0.01f);
  EXPECT_FLOAT_EQ(v.covariance[11], 0.09f);
}

TEST(FlightLinkCore, LinkStateFollowsTheFcHeartbeat) {
  fl::Params p = params();
  p.link_timeout_s = 3.0;
  fl::FlightLink link(p);
  EXPECT_EQ(link.link_state(0), fl::LinkState::Waiting);
  fl::Heartbeat hb;
  hb.type = fl::kMavTypeQuadrotor;
  hb.autopilot = fl::kMavAutopilotPx4;
  Fc fc;
  fc.add(hb);
  link.receive(fc.bytes, 1000 * kMs, true, [](const fl::ImuReading&) {});
  EXPECT_EQ(link.link_state(2000 * kMs), fl::LinkState::Up);
  EXPECT_EQ(link.link_state(4100 * kMs), fl::LinkState::Lost);
  EXPECT_EQ(link.link_state(4200 * kMs), fl::LinkState::Lost);
  EXPECT_EQ(link.counters().link_losses, 1u);
  // A heartbeat from another system does not count.
  fl::Encoder other(2, 1);
  Bytes b;
  fl::encode(other, hb, b);
  link.receive(b, 5000 * kMs, true, [](const fl::ImuReading&) {});
  EXPECT_EQ(link.link_state(5000 * kMs), fl::LinkState::Lost);
  EXPECT_EQ(link.counters().other_system, 1u);
  link.receive(fc.bytes, 6000 * kMs, true, [](const fl::ImuReading&) {});
  EXPECT_EQ(link.link_state(6000 * kMs), fl::LinkState::Up);
}

TEST(FlightLinkCore, OwnHeartbeatAtItsRate) {
  fl::FlightLink link(params());
  Bytes out;
  EXPECT_TRUE(link.heartbeat_due(0, out));
  EXPECT_FALSE(link.heartbeat_due(500 * kMs, out));
  EXPECT_TRUE(link.heartbeat_due(1000 * kMs, out));
  const auto frames = parse(out);
  ASSERT_EQ(frames.size(), 2u);
  fl::Heartbeat hb;
  ASSERT_TRUE(fl::decode(frames[0], hb));
  EXPECT_EQ(hb.type, 18);  // MAV_TYPE_ONBOARD_CONTROLLER
  EXPECT_EQ(hb.autopilot, 8);
  EXPECT_EQ(hb.mavlink_version, 3);
}

TEST(FlightLinkCore, HostMonotonicClockUsesTheSmallestArrivalOffset) {
  fl::Params p = params();
  p.clock = fl::ClockMode::HostMonotonic;
  fl::FlightLink link(p);
  std::vector<fl::ImuReading> got;
  auto cb = [&](const fl::ImuReading& r) { got.push_back(r); };
  fl::ScaledImu s;
  s.time_boot_ms = 100;
  Fc a;
  a.add(s);
  link.receive(a.bytes, 5'000 * kMs + 3 * kMs, true, cb);  // 3 ms transport delay
  s.time_boot_ms = 110;
  Fc b;
  b.add(s);
  link.receive(b.bytes, 5'010 * kMs + 1 * kMs, true, cb);  // 1 ms delay: better offset
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].stamp_ns, 5'003 * kMs);
  EXPECT_EQ(got[1].stamp_ns, 5'011 * kMs);
  EXPECT_EQ(link.clock_offset_ns(), 4'901 * kMs);
}
