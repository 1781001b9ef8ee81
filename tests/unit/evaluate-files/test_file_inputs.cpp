// GIVEN small hand-written IMU CSV and TUM texts WHEN read THEN the values are the ones written
// (offsets added, quaternions normalised), and a malformed line is an error naming the file, the
// line and what was expected.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "mmeloc/evaluate/file_inputs.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/dca1000_reader.hpp"

namespace ev = mmeloc::evaluate;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path dir = fs::path(MMELOC_BINARY_DIR) / "testing" / "evaluate-files";
  fs::create_directories(dir);
  return dir / name;
}

fs::path write(const std::string& name, const std::string& text) {
  const fs::path p = scratch(name);
  std::ofstream(p) << text;
  return p;
}

// The message of the InputFileError `f` throws ("" when it throws none).
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const ev::InputFileError& e) {
    return e.what();
  }
  return "";
}

std::vector<mmeloc::optimizer::ImuSample> imu_from(const std::string& text,
                                                   std::int64_t offset_ns = 0) {
  std::istringstream in(text);
  return ev::read_imu_csv(in, "imu.csv", offset_ns);
}

}  // namespace

TEST(EvaluateFilesImuCsv, GivenTwoSamplesThenEveryFieldAsWrittenAndTheOffsetAdded) {
  const auto s = imu_from(
      "# IMU of pad A\n"
      "t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz\n"
      "1000000000,0.1,-0.2,9.81,0.01,0.02,-0.03,1,0,0,0\n"
      "\n"
      "1002500000, 0.5 ,0,9.8,0,0,0.25,,,,\r\n",
      -500'000'000);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(s[0].stamp_ns, 500'000'000);
  EXPECT_DOUBLE_EQ(s[0].accel.x(), 0.1);
  EXPECT_DOUBLE_EQ(s[0].accel.y(), -0.2);
  EXPECT_DOUBLE_EQ(s[0].accel.z(), 9.81);
  EXPECT_DOUBLE_EQ(s[0].gyro.z(), -0.03);
  ASSERT_TRUE(s[0].q_WD.has_value());
  EXPECT_DOUBLE_EQ(s[0].q_WD->w(), 1.0);
  EXPECT_EQ(s[1].stamp_ns, 502'500'000);
  EXPECT_DOUBLE_EQ(s[1].accel.x(), 0.5);
  EXPECT_DOUBLE_EQ(s[1].gyro.z(), 0.25);
  EXPECT_FALSE(s[1].q_WD.has_value());  // four empty fields: no orientation
}

TEST(EvaluateFilesImuCsv, GivenANearlyUnitQuaternionThenNormalised) {
  // |q| = sqrt(0.7^2 + 0.7143^2) = 1.000113...: within 1e-3, scaled to unit length.
  const auto s = imu_from("t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz\n5,0,0,9.8,0,0,0,0.7,0,0,0.7143\n");
  ASSERT_EQ(s.size(), 1u);
  ASSERT_TRUE(s[0].q_WD);
  const double n = std::sqrt(0.7 * 0.7 + 0.7143 * 0.7143);
  EXPECT_NEAR(s[0].q_WD->w(), 0.7 / n, 1e-15);
  EXPECT_NEAR(s[0].q_WD->z(), 0.7143 / n, 1e-15);
  EXPECT_NEAR(s[0].q_WD->norm(), 1.0, 1e-15);
}

TEST(EvaluateFilesImuCsv, GivenWrittenSamplesThenReadBackExactly) {
  std::vector<mmeloc::optimizer::ImuSample> in(2);
  in[0].stamp_ns = 123;
  in[0].accel = {0.1, 1.0 / 3.0, 9.80665};
  in[0].gyro = {-1e-5, 2.5, 0};
  in[0].q_WD = Eigen::Quaterniond(std::sqrt(0.5), 0, 0, std::sqrt(0.5));
  in[1].stamp_ns = 2'500'123;
  std::stringstream ss;
  ev::write_imu_csv(ss, in);
  const auto out = ev::read_imu_csv(ss, "written.csv");
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].stamp_ns, 123);
  EXPECT_EQ(out[0].accel, in[0].accel);
  EXPECT_EQ(out[0].gyro, in[0].gyro);
  ASSERT_TRUE(out[0].q_WD);
  EXPECT_NEAR(out[0].q_WD->angularDistance(*in[0].q_WD), 0.0, 1e-15);
  EXPECT_FALSE(out[1].q_WD);
}

TEST(EvaluateFilesImuCsv, GivenMalformedLinesThenTheErrorNamesFileLineAndWhatWasExpected) {
  const std::string h = "t_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz\n";
  const std::string ok = "1,0,0,9.8,0,0,0,1,0,0,0\n";
  auto err = [&](const std::string& text) { return error_of([&] { imu_from(text); }); };

  std::string e = err("t,ax,ay,az,gx,gy,gz\n" + ok);
  EXPECT_NE(e.find("imu.csv:1:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected the header line 't_ns,ax,ay,az,gx,gy,gz,qw,qx,qy,qz'"),
            std::string::npos)
      << e;

  e = err(h + ok + "2,0,0,9.8,0,0,0,1,0,0\n");  // 10 fields
  EXPECT_NE(e.find("imu.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 11 comma-separated fields"), std::string::npos) << e;
  EXPECT_NE(e.find("got 10"), std::string::npos) << e;

  e = err(h + "1.5,0,0,9.8,0,0,0,1,0,0,0\n");
  EXPECT_NE(e.find("imu.csv:2: field 't_ns': expected an integer"), std::string::npos) << e;

  e = err(h + "1,0,zero,9.8,0,0,0,1,0,0,0\n");
  EXPECT_NE(e.find("imu.csv:2: field 'ay': expected a finite number, got 'zero'"),
            std::string::npos)
      << e;

  e = err(h + "1,0,0,9.8,0,0,nan,1,0,0,0\n");
  EXPECT_NE(e.find("imu.csv:2: field 'gz'"), std::string::npos) << e;

  e = err(h + ok + ok);  // same stamp twice
  EXPECT_NE(e.find("imu.csv:3:"), std::string::npos) << e;
  EXPECT_NE(e.find("must increase"), std::string::npos) << e;

  e = err(h + "1,0,0,9.8,0,0,0,1,0,,\n");
  EXPECT_NE(e.find("imu.csv:2: fields 'qw,qx,qy,qz': expected all four or none"), std::string::npos)
      << e;

  e = err(h + "1,0,0,9.8,0,0,0,1,0,0,0.1\n");  // |q| = 1.005
  EXPECT_NE(e.find("imu.csv:2: quaternion q_WD is not unit length"), std::string::npos) << e;

  e = err("");
  EXPECT_NE(e.find("imu.csv:1: empty"), std::string::npos) << e;
}

TEST(EvaluateFilesImuCsv, GivenAMissingFileThenTheErrorNamesIt) {
  const std::string e = error_of([] { ev::read_imu_csv("/nonexistent/imu.csv"); });
  EXPECT_NE(e.find("/nonexistent/imu.csv: cannot open"), std::string::npos) << e;
}

TEST(EvaluateFilesTum, GivenThreePosesThenStampsInNanosecondsPlusTheOffset) {
  const fs::path p = write("truth_ok.tum",
                           "# timestamp tx ty tz qx qy qz qw\n"
                           "10.000000000 0.5 -0.25 1.5 0 0 0 1\n"
                           "10.001 0.501 -0.25 1.499 0 0 0.7071068 0.7071068\n"
                           "10.0025 0.502 -0.24 1.498 0 0 0 1\n");
  const auto t = ev::read_truth_tum(p.string(), 2'000'000'000);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(t[0].stamp_ns, 12'000'000'000);
  EXPECT_EQ(t[1].stamp_ns, 12'001'000'000);
  EXPECT_EQ(t[2].stamp_ns, 12'002'500'000);
  EXPECT_DOUBLE_EQ(t[0].p.x(), 0.5);
  EXPECT_DOUBLE_EQ(t[0].p.y(), -0.25);
  EXPECT_DOUBLE_EQ(t[1].p.z(), 1.499);
  EXPECT_DOUBLE_EQ(t[2].p.y(), -0.24);
}

TEST(EvaluateFilesTum, GivenMalformedLinesThenTheErrorNamesFileAndLine) {
  const fs::path seven = write("truth_seven.tum", "1.0 0 0 0 0 0 0 1\n2.0 0 0 0 0 0 1\n");
  std::string e = error_of([&] { ev::read_truth_tum(seven.string()); });
  EXPECT_NE(e.find(seven.string() + ":2:"), std::string::npos) << e;
  EXPECT_NE(e.find("expected 8 numbers 'timestamp tx ty tz qx qy qz qw'"), std::string::npos) << e;

  const fs::path back = write("truth_back.tum", "1.0 0 0 0 0 0 0 1\n0.5 0 0 0 0 0 0 1\n");
  e = error_of([&] { ev::read_truth_tum(back.string()); });
  EXPECT_NE(e.find(back.string() + ":2: timestamp not increasing"), std::string::npos) << e;

  const fs::path empty = write("truth_empty.tum", "# nothing\n");
  e = error_of([&] { ev::read_truth_tum(empty.string()); });
  EXPECT_NE(e.find(empty.string() + ": no pose"), std::string::npos) << e;
}

TEST(EvaluateFilesInputs, GivenAnEventFileOfGarbageThenTheErrorNamesTheFileAndTheFormats) {
  const fs::path p = write("garbage.raw", std::string("\x01\x02\x03\xff\xfe not events", 16));
  ev::EventFileOptions o;
  o.path = p.string();
  const std::string e = error_of([&] { ev::EventFileInput in(o); });
  EXPECT_NE(e.find(p.string() + ": byte "), std::string::npos) << e;
  EXPECT_NE(e.find("expected an event file"), std::string::npos) << e;
}

TEST(EvaluateFilesInputs, GivenAUartCaptureOfGarbageThenTheErrorNamesTheByteOffset) {
  const fs::path p = write("garbage.uart", std::string(100, 'x'));
  ev::RadarFileOptions o;
  o.path = p.string();
  o.chirp_cfg = "config/radar/iwr1843_200hz.cfg";
  ev::RadarFileInput in(o);
  mmeloc::radar_driver::RadarFrame f;
  const std::string e = error_of([&] { in.next(f); });
  EXPECT_NE(e.find(p.string() + ": byte 0: UART garbage"), std::string::npos) << e;
  EXPECT_NE(e.find("expected TI mmWave SDK 3.x TLV packets"), std::string::npos) << e;
}

TEST(EvaluateFilesInputs, GivenADca1000CaptureThenFramesStampedOffsetPlusIndexTimesPeriod) {
  const auto chirp = mmeloc::radar_driver::load_chirp_config("config/radar/iwr1843_200hz.cfg");
  const std::size_t frame_bytes = mmeloc::radar_driver::dca1000_layout(chirp).bytes_per_frame();
  const fs::path p = scratch("three_frames.bin");
  std::ofstream(p, std::ios::binary) << std::string(3 * frame_bytes, '\0');
  ev::RadarFileOptions o;
  o.kind = ev::RadarFileKind::kDca1000;
  o.path = p.string();
  o.chirp_cfg = "config/radar/iwr1843_200hz.cfg";
  o.antennas = mmeloc::geometry::load_calibration("config/calibration/pad_default.yaml").radar;
  o.offset_ns = 7'000'000'000;
  ev::RadarFileInput in(o);
  const std::int64_t period = std::llround(chirp.frame_period_s * 1e9);
  EXPECT_EQ(period, 5'000'000);  // the shipped .cfg runs at 200 Hz
  mmeloc::radar_driver::RadarFrame f;
  for (std::int64_t k = 0; k < 3; ++k) {
    ASSERT_TRUE(in.next(f)) << k;
    EXPECT_EQ(f.stamp_ns, 7'000'000'000 + k * period);
    EXPECT_EQ(f.frame_number, static_cast<std::uint32_t>(k));
  }
  EXPECT_FALSE(in.next(f));

  // Not a whole number of frames: the error names the file and the layout expected.
  const fs::path bad = scratch("partial_frame.bin");
  std::ofstream(bad, std::ios::binary) << std::string(frame_bytes + 2, '\0');
  o.path = bad.string();
  const std::string e = error_of([&] { ev::RadarFileInput x(o); });
  EXPECT_NE(e.find(bad.string()), std::string::npos) << e;
  EXPECT_NE(e.find("expected a DCA1000 raw capture of whole frames of"), std::string::npos) << e;
}
