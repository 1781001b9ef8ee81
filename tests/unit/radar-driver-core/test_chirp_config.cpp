// The .cfg parser on the shipped 200 Hz IWR1843 profile (derived figures computed by hand) and on
// broken configurations (each error names its line).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "mmeloc/radar_driver/chirp_config.hpp"

using namespace mmeloc::radar_driver;

namespace {

const char* kShipped = "config/radar/iwr1843_200hz.cfg";

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A minimal valid configuration; line numbers below refer to it.
const std::string kMinimal =
    "sensorStop\n"                                       // 1
    "flushCfg\n"                                         // 2
    "dfeDataOutputMode 1\n"                              // 3
    "channelCfg 15 7 0\n"                                // 4
    "adcCfg 2 1\n"                                       // 5
    "adcbufCfg -1 0 1 1 1\n"                             // 6
    "profileCfg 0 77 7 5 57 0 0 70 1 256 5000 0 0 30\n"  // 7
    "chirpCfg 0 0 0 0 0 0 0 1\n"                         // 8
    "chirpCfg 1 1 0 0 0 0 0 4\n"                         // 9
    "chirpCfg 2 2 0 0 0 0 0 2\n"                         // 10
    "frameCfg 0 2 16 0 5 1 0\n"                          // 11
    "sensorStart\n";                                     // 12

std::string replace_line(const std::string& text, int line, const std::string& with) {
  std::istringstream in(text);
  std::string out, l;
  for (int n = 1; std::getline(in, l); ++n) out += (n == line ? with : l) + "\n";
  return out;
}

::testing::AssertionResult has_error(const ChirpConfigParse& p, int line, const std::string& part) {
  for (const CfgError& e : p.errors) {
    if (e.line == line && e.message.find(part) != std::string::npos) {
      return ::testing::AssertionSuccess();
    }
  }
  auto r = ::testing::AssertionFailure()
           << "no error on line " << line << " containing '" << part << "'; errors:";
  for (const CfgError& e : p.errors) r << "\n  " << e.to_string();
  return r;
}

}  // namespace

TEST(ChirpConfig, GivenTheShipped200HzProfileThenTheChirpFiguresAreTheHandComputedOnes) {
  // GIVEN / WHEN
  const ChirpConfig c = load_chirp_config(kShipped);
  // THEN the commands as given, in SI units
  EXPECT_DOUBLE_EQ(c.start_frequency_hz, 77e9);
  EXPECT_DOUBLE_EQ(c.slope_hz_per_s, 70e12);
  EXPECT_DOUBLE_EQ(c.idle_time_s, 7e-6);
  EXPECT_DOUBLE_EQ(c.adc_start_time_s, 5e-6);
  EXPECT_DOUBLE_EQ(c.ramp_end_time_s, 57e-6);
  EXPECT_EQ(c.num_adc_samples, 256);
  EXPECT_DOUBLE_EQ(c.sample_rate_hz, 5e6);
  EXPECT_TRUE(c.complex_adc);
  EXPECT_EQ(c.tx_order, (std::vector<int>{0, 2, 1}));  // TX1, TX3, TX2 from masks 1, 4, 2
  EXPECT_EQ(c.num_loops, 16);
  EXPECT_EQ(c.chirps_per_frame(), 48);
  EXPECT_DOUBLE_EQ(c.frame_period_s, 5e-3);
  EXPECT_EQ(c.rx_mask, 15u);
  EXPECT_EQ(c.tx_mask, 7u);
  EXPECT_EQ(c.num_rx(), 4);
  EXPECT_EQ(c.rx_channels(), (std::vector<int>{0, 1, 2, 3}));
  EXPECT_EQ(c.num_virtual_antennas(), 12);
  // Derived: T_adc = 256 / 5 MHz = 51.2 us; B = 70 MHz/us x 51.2 us = 3.584 GHz;
  // c / (2 B) = 299792458 / 7.168e9 = 0.0418237 m; max range c fs / (2 K) = 10.70687 m;
  // centre 77 GHz + 70 MHz/us x (5 + 25.6) us = 79.142 GHz, lambda = 3.78803 mm;
  // chirp 7 + 57 = 64 us, loop 3 x 64 = 192 us; v_max = lambda / (4 x 192 us) = 4.93233 m/s;
  // Doppler resolution lambda / (2 x 16 x 192 us) = 0.616542 m/s; chirps 16 x 192 us = 3.072 ms.
  EXPECT_NEAR(c.adc_sampling_time_s(), 51.2e-6, 1e-15);
  EXPECT_NEAR(c.bandwidth_hz(), 3.584e9, 1.0);
  EXPECT_NEAR(c.range_resolution_m(), 0.0418237, 1e-7);
  EXPECT_NEAR(c.max_range_m(), 10.70687, 1e-5);
  EXPECT_NEAR(c.centre_frequency_hz(), 79.142e9, 1.0);
  EXPECT_NEAR(c.wavelength_m(), 3.78803e-3, 1e-8);
  EXPECT_NEAR(c.chirp_period_s(), 64e-6, 1e-15);
  EXPECT_NEAR(c.loop_period_s(), 192e-6, 1e-15);
  EXPECT_NEAR(c.max_velocity_mps(), 4.93233, 1e-5);
  EXPECT_NEAR(c.doppler_resolution_mps(), 0.616542, 1e-6);
  EXPECT_NEAR(c.active_frame_time_s(), 3.072e-3, 1e-12);
  EXPECT_NEAR(c.frame_rate_hz(), 200.0, 1e-9);
  // The demo settings
  EXPECT_TRUE(c.demo.clutter_removal);
  EXPECT_TRUE(c.demo.gui_detected_objects);
  EXPECT_FALSE(c.demo.gui_range_profile);
  ASSERT_EQ(c.demo.cfar.size(), 2u);
  EXPECT_EQ(c.demo.cfar[0].window_length, 8);
  EXPECT_DOUBLE_EQ(c.demo.cfar[1].threshold_db, 15.0);
  EXPECT_EQ(c.demo.rx_phase_comp_re_im.size(), 24u);
  EXPECT_TRUE(c.warnings.empty());
  ASSERT_TRUE(c.frame.has_value());
  EXPECT_EQ(c.frame->line, 25);
}

TEST(ChirpConfig, GivenTheDefaultsOfAHandBuiltConfigThenTheyAreTheShippedProfile) {
  const ChirpConfig shipped = load_chirp_config(kShipped);
  const ChirpConfig d;
  EXPECT_DOUBLE_EQ(d.start_frequency_hz, shipped.start_frequency_hz);
  EXPECT_DOUBLE_EQ(d.slope_hz_per_s, shipped.slope_hz_per_s);
  EXPECT_DOUBLE_EQ(d.idle_time_s, shipped.idle_time_s);
  EXPECT_DOUBLE_EQ(d.adc_start_time_s, shipped.adc_start_time_s);
  EXPECT_DOUBLE_EQ(d.ramp_end_time_s, shipped.ramp_end_time_s);
  EXPECT_EQ(d.num_adc_samples, shipped.num_adc_samples);
  EXPECT_DOUBLE_EQ(d.sample_rate_hz, shipped.sample_rate_hz);
  EXPECT_EQ(d.tx_order, shipped.tx_order);
  EXPECT_EQ(d.num_loops, shipped.num_loops);
  EXPECT_DOUBLE_EQ(d.frame_period_s, shipped.frame_period_s);
  EXPECT_EQ(d.rx_mask, shipped.rx_mask);
}

TEST(ChirpConfig, GivenTheShippedProfileThenTheCommandLinesToSendSkipComments) {
  const std::string text = read_text(kShipped);
  const auto lines = cfg_command_lines(text);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines.front().text, "sensorStop");
  EXPECT_EQ(lines.front().line, 11);
  EXPECT_EQ(lines.back().text, "sensorStart");
  for (const auto& l : lines) EXPECT_NE(l.text.front(), '%');
  EXPECT_EQ(lines.size(), 29u);
}

TEST(ChirpConfig, GivenCrlfCommentsAndTabsThenTheSameConfig) {
  std::string text = "% a comment\r\n\r\n";
  for (char ch : kMinimal) {
    if (ch == '\n')
      text += "\r\n";
    else if (ch == ' ')
      text += " \t";
    else
      text += ch;
  }
  const ChirpConfigParse p = parse_chirp_config(text);
  ASSERT_TRUE(p.ok()) << p.errors.front().to_string();
  EXPECT_EQ(p.config->num_adc_samples, 256);
  EXPECT_EQ(p.config->frame->line, 13);
}

TEST(ChirpConfig, GivenAnUnknownCommandThenTheErrorNamesItsLine) {
  const ChirpConfigParse p = parse_chirp_config(replace_line(kMinimal, 6, "fancyCfg 1 2 3"));
  EXPECT_FALSE(p.ok());
  EXPECT_TRUE(has_error(p, 6, "fancyCfg: unknown command"));
}

TEST(ChirpConfig, GivenAWrongArgumentCountOrValueThenTheErrorNamesLineAndArgument) {
  auto p =
      parse_chirp_config(replace_line(kMinimal, 7, "profileCfg 0 77 7 5 57 0 0 70 1 256 5000 0 0"));
  EXPECT_TRUE(has_error(p, 7, "takes 14 arguments, got 13"));
  p = parse_chirp_config(
      replace_line(kMinimal, 7, "profileCfg 0 77 7 5 57 0 0 70 1 25x 5000 0 0 30"));
  EXPECT_TRUE(has_error(p, 7, "argument 10 (numAdcSamples) '25x' is not an integer"));
  p = parse_chirp_config(replace_line(kMinimal, 4, "channelCfg 15 9 0"));
  EXPECT_TRUE(has_error(p, 4, "argument 2 (txChannelEn) 9 outside [1, 7]"));
  p = parse_chirp_config(replace_line(kMinimal, 3, "dfeDataOutputMode 3"));
  EXPECT_TRUE(has_error(p, 3, "not supported"));
}

TEST(ChirpConfig, GivenAChirpOnATransmitterNotEnabledThenTheErrorNamesTheChirpLine) {
  const auto p = parse_chirp_config(replace_line(kMinimal, 4, "channelCfg 15 3 0"));
  EXPECT_FALSE(p.ok());
  EXPECT_TRUE(has_error(p, 9, "txEnableMask 4 uses a TX not enabled by channelCfg on line 4"));
}

TEST(ChirpConfig, GivenAFrameOverAnUndefinedChirpThenTheErrorNamesTheFrameLine) {
  const auto p = parse_chirp_config(replace_line(kMinimal, 11, "frameCfg 0 3 16 0 5 1 0"));
  EXPECT_TRUE(has_error(p, 11, "chirp 3 is not defined by any chirpCfg"));
}

TEST(ChirpConfig, GivenInconsistentTimingOrBandThenTheErrorNamesTheLine) {
  // ADC: 5 us + 256 / 4 Msps = 69 us > 57 us ramp
  auto p = parse_chirp_config(
      replace_line(kMinimal, 7, "profileCfg 0 77 7 5 57 0 0 70 1 256 4000 0 0 30"));
  EXPECT_TRUE(has_error(p, 7, "ADC sampling ends at 69 us"));
  // ramp 77 + 100 x 57 / 1000 = 82.7 GHz
  p = parse_chirp_config(
      replace_line(kMinimal, 7, "profileCfg 0 77 7 5 57 0 0 100 1 256 5000 0 0 30"));
  EXPECT_TRUE(has_error(p, 7, "the ramp ends at 82.7 GHz"));
  // frame: 16 x 3 x 64 us = 3.072 ms > 3 ms
  p = parse_chirp_config(replace_line(kMinimal, 11, "frameCfg 0 2 16 0 3 1 0"));
  EXPECT_TRUE(
      has_error(p, 11, "framePeriodicity 3 ms is shorter than the frame's chirps (3.072 ms)"));
  // real ADC but complex ADC buffer
  p = parse_chirp_config(replace_line(kMinimal, 5, "adcCfg 2 0"));
  EXPECT_TRUE(has_error(p, 6, "disagrees with adcCfg on line 5"));
  // a chirp on two TX at once
  p = parse_chirp_config(replace_line(kMinimal, 8, "chirpCfg 0 0 0 0 0 0 0 3"));
  EXPECT_TRUE(has_error(p, 8, "only one TX per chirp"));
  // a chirp on an undefined profile
  p = parse_chirp_config(replace_line(kMinimal, 9, "chirpCfg 1 1 2 0 0 0 0 4"));
  EXPECT_TRUE(has_error(p, 9, "profile 2 is not defined"));
}

TEST(ChirpConfig, GivenARepeatedCommandOrAMissingOneThenErrors) {
  auto p = parse_chirp_config(replace_line(kMinimal, 12, "channelCfg 15 7 0"));
  EXPECT_TRUE(has_error(p, 12, "given twice (first on line 4)"));
  p = parse_chirp_config(replace_line(kMinimal, 11, "% no frame"));
  EXPECT_TRUE(has_error(p, 0, "missing frameCfg"));
  // flushCfg forgets everything before it
  p = parse_chirp_config(kMinimal + "flushCfg\n");
  EXPECT_TRUE(has_error(p, 0, "missing channelCfg"));
}

TEST(ChirpConfig, GivenSeveralErrorsThenAllAreReported) {
  std::string text = replace_line(kMinimal, 4, "channelCfg 15 7");
  text = replace_line(text, 6, "bogus");
  const auto p = parse_chirp_config(text);
  EXPECT_TRUE(has_error(p, 4, "takes 3 arguments"));
  EXPECT_TRUE(has_error(p, 6, "unknown command"));
}

TEST(ChirpConfig, GivenABadFileThenLoadThrowsNamingFileAndLine) {
  const std::string path = ::testing::TempDir() + "/bad.cfg";
  std::ofstream(path) << replace_line(kMinimal, 10, "chirpCfg 2 2 0 0 0 0 0 x");
  try {
    load_chirp_config(path);
    FAIL() << "expected ChirpConfigError";
  } catch (const ChirpConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":10: chirpCfg: argument 8"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_chirp_config(::testing::TempDir() + "/does_not_exist.cfg"), ChirpConfigError);
}
