// The shipped calibration loads with the values its comments derive, and bad ones are refused.
#include "mmeloc/config/reader.hpp"
#include "mmeloc/geometry/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

using namespace mmeloc::geometry;

TEST(Calibration, GivenEveryShippedCalibrationThenItLoads) {
  int n = 0;
  for (const auto& entry : std::filesystem::directory_iterator("config/calibration")) {
    if (entry.path().extension() != ".yaml") continue;
    EXPECT_NO_THROW(load_calibration(entry.path().string())) << entry.path();
    ++n;
  }
  EXPECT_GE(n, 1);
}

TEST(Calibration, GivenDefaultPadThenIntrinsicsMatchEvk4FieldOfView) {
  const Calibration c = load_calibration("config/calibration/pad_default.yaml");
  EXPECT_EQ(c.camera.width, 1280);
  EXPECT_EQ(c.camera.height, 720);
  EXPECT_NEAR(c.camera.fx, 640.0 / std::tan(23.5 * std::numbers::pi / 180.0), 0.01);  // 1471.90
  EXPECT_NEAR((c.T_ER.translation() - Eigen::Vector3d(0.06, 0.0, -0.01)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((c.T_ER.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-12);
}

TEST(Calibration, GivenIwr1843LayoutThenVirtualArrayHasEightAzimuthAndFourElevatedElements) {
  const Calibration c = load_calibration("config/calibration/pad_default.yaml");
  const auto va = c.radar.virtual_array();
  ASSERT_EQ(va.size(), 12u);
  int azimuth_row = 0, elevated_row = 0;
  for (const auto& e : va) (e.y_half_lambda == 0.0 ? azimuth_row : elevated_row)++;
  EXPECT_EQ(azimuth_row, 8);
  EXPECT_EQ(elevated_row, 4);
  // TX2 + RX1: (2, 1); TX3 + RX4: (4 + 3, 0).
  EXPECT_DOUBLE_EQ(va[4].x_half_lambda, 2.0);
  EXPECT_DOUBLE_EQ(va[4].y_half_lambda, 1.0);
  EXPECT_DOUBLE_EQ(va[11].x_half_lambda, 7.0);
}

TEST(Calibration, GivenNonUnitQuaternionThenErrorNamesTheKey) {
  const std::string path = ::testing::TempDir() + "/bad_calib.yaml";
  std::ifstream in("config/calibration/pad_default.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const std::string good = "rotation_wxyz: [1.0, 0.0, 0.0, 0.0]\n  translation_m: [0.06";
  const auto pos = text.find(good);
  ASSERT_NE(pos, std::string::npos);
  text.replace(pos, good.size(), "rotation_wxyz: [0.9, 0.0, 0.0, 0.0]\n  translation_m: [0.06");
  std::ofstream(path) << text;
  try {
    load_calibration(path);
    FAIL() << "expected ConfigError";
  } catch (const mmeloc::config::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "T_ER.rotation_wxyz");
    EXPECT_NE(e.problem().find("unit quaternion"), std::string::npos);
  }
}

TEST(Calibration, GivenDefaultPadThenSecondCameraIsTwentyCentimetresAlongMinusX) {
  const Calibration c = load_calibration("config/calibration/pad_default.yaml");
  ASSERT_TRUE(c.second_camera.has_value());
  EXPECT_EQ(c.second_camera->camera.width, 1280);
  EXPECT_NEAR((c.second_camera->T_EE2.translation() - Eigen::Vector3d(-0.20, 0, 0)).norm(), 0.0,
              1e-12);
}

TEST(Calibration, GivenSecondCameraThenItsViewReexpressesRadarAndPadPoses) {
  Calibration c;
  c.T_ER.translation() = Eigen::Vector3d(0.06, 0.0, -0.01);
  c.T_WE.translation() = Eigen::Vector3d(0.0, 0.0, 0.05);
  SecondCamera s;
  s.camera.fx = 1000.0;
  // E2 rotated 90 degrees about z and 0.2 m along -x of E.
  s.T_EE2 = Eigen::Isometry3d::Identity();
  s.T_EE2.linear() = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).matrix();
  s.T_EE2.translation() = Eigen::Vector3d(-0.2, 0.0, 0.0);
  EXPECT_FALSE(second_camera_view(c).has_value());
  c.second_camera = s;
  const auto v = second_camera_view(c);
  ASSERT_TRUE(v.has_value());
  EXPECT_DOUBLE_EQ(v->camera.fx, 1000.0);
  EXPECT_FALSE(v->second_camera.has_value());
  // The radar origin (0.06, 0, -0.01) in E is (0.26, 0, -0.01) from E2's origin along E's axes;
  // E2's x is E's y and E2's y is E's -x, so in E2 it is (0, -0.26, -0.01).
  EXPECT_NEAR((v->T_ER.translation() - Eigen::Vector3d(0.0, -0.26, -0.01)).norm(), 0.0, 1e-12);
  // The second camera's centre in W: (-0.2, 0, 0.05).
  EXPECT_NEAR((v->T_WE.translation() - Eigen::Vector3d(-0.2, 0.0, 0.05)).norm(), 0.0, 1e-12);
  // A point seen from either camera lands at the same place in W.
  const Eigen::Vector3d p_E(0.3, -0.4, 3.0);
  const Eigen::Vector3d p_E2 = s.T_EE2.inverse() * p_E;
  EXPECT_NEAR((v->T_WE * p_E2 - c.T_WE * p_E).norm(), 0.0, 1e-12);
}

TEST(Calibration, GivenSecondCameraWithoutPoseThenErrorNamesTheKey) {
  const std::string path = ::testing::TempDir() + "/bad_second_camera.yaml";
  std::ifstream in("config/calibration/pad_default.yaml");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  const auto pos = text.find("  T_EE2:");
  ASSERT_NE(pos, std::string::npos);
  text.resize(pos);
  std::ofstream(path) << text;
  try {
    load_calibration(path);
    FAIL() << "expected ConfigError";
  } catch (const mmeloc::config::ConfigError& e) {
    EXPECT_EQ(e.key_path(), "second_camera.T_EE2");
    EXPECT_NE(e.problem().find("missing required key"), std::string::npos) << e.problem();
  }
}
