// mmeloc-radar-info: summarises a radar capture.
//   UART capture (TI SDK 3.x data port stream): frames, frame-number range, SDK version and
//   platform, TLV types, points per frame, and every parse error with its byte offset.
//   DCA1000 raw ADC capture (.bin) with the .cfg it was recorded with: frames, and per frame the
//   range-profile peak and the points the host FMCW chain detects.
// Exit codes: 0 ok; 2 bad command line or configuration; 3 unusable capture (unreadable, no valid
// frame, size not fitting the configuration, or parse errors with --strict).
#include "mmeloc/app/main.hpp"

#include <fmt/core.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/radar_driver/chirp_config.hpp"
#include "mmeloc/radar_driver/dca1000_reader.hpp"
#include "mmeloc/radar_driver/fmcw_processor.hpp"
#include "mmeloc/radar_driver/uart_tlv_parser.hpp"

namespace rd = mmeloc::radar_driver;
using mmeloc::app::ExitCode;

namespace {

ExitCode input_error(const std::string& message) {
  std::fprintf(stderr, "mmeloc-radar-info: %s\n", message.c_str());
  return ExitCode::kInputError;
}

ExitCode uart_info(const std::string& file, bool strict, std::size_t max_errors_shown) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return input_error(file + ": cannot be read");
  std::uint64_t frames = 0, points = 0;
  std::uint32_t first_fn = 0, last_fn = 0;
  std::size_t min_pts = ~std::size_t{0}, max_pts = 0;
  std::set<std::uint32_t> versions, platforms;
  std::vector<rd::UartParseError> errors;
  rd::UartTlvParser parser(
      [&](const rd::RadarFrame& f) {
        if (frames == 0) first_fn = f.frame_number;
        last_fn = f.frame_number;
        ++frames;
        points += f.points.size();
        min_pts = std::min(min_pts, f.points.size());
        max_pts = std::max(max_pts, f.points.size());
        versions.insert(f.sdk_version);
        platforms.insert(f.platform);
      },
      [&](const rd::UartParseError& e) {
        if (errors.size() < max_errors_shown) errors.push_back(e);
      });
  // Read in the chunks a serial port would deliver: the parser is streaming.
  std::vector<std::uint8_t> chunk(64 * 1024);
  while (in) {
    in.read(reinterpret_cast<char*>(chunk.data()), static_cast<std::streamsize>(chunk.size()));
    parser.feed(std::span(chunk).first(static_cast<std::size_t>(in.gcount())));
  }
  parser.finish();
  const rd::UartParserStats& s = parser.stats();

  fmt::print("{}: TI mmWave SDK UART capture, {} bytes\n", file, s.bytes_in);
  fmt::print("  frames            {} (dropped {}, frame-number gaps {}, resets {})\n", frames,
             s.frames_dropped, s.frame_number_gaps, s.frame_number_resets);
  if (frames > 0) {
    fmt::print("  frame numbers     {} .. {}\n", first_fn, last_fn);
    for (std::uint32_t v : versions)
      fmt::print("  SDK version       {}\n", rd::format_sdk_version(v));
    for (std::uint32_t p : platforms) fmt::print("  platform          0x{:X}\n", p);
    std::string types;
    for (std::uint32_t t = 0; t < 32; ++t) {
      if (s.tlv_types_seen & (1u << t)) types += (types.empty() ? "" : " ") + std::to_string(t);
    }
    fmt::print("  TLV types         {}\n", types);
    fmt::print("  points            {} total, per frame min {} / mean {:.2f} / max {}\n", points,
               min_pts, static_cast<double>(points) / static_cast<double>(frames), max_pts);
  }
  fmt::print("  errors            {} (garbage bytes {})\n", s.errors, s.garbage_bytes);
  for (std::size_t k = 0; k < rd::kUartErrorKindCount; ++k) {
    if (s.errors_by_kind[k] > 0) {
      fmt::print("    {:<20} {}\n", rd::to_string(static_cast<rd::UartErrorKind>(k)),
                 s.errors_by_kind[k]);
    }
  }
  for (const rd::UartParseError& e : errors) {
    fmt::print("    offset {:>10}: {}: {}{}\n", e.offset, rd::to_string(e.kind), e.detail,
               e.frame_dropped ? " (frame dropped)" : "");
  }
  if (s.errors > errors.size()) fmt::print("    ... {} more\n", s.errors - errors.size());
  if (frames == 0) return input_error(file + ": no valid SDK 3.x UART frame found");
  if (strict && s.errors > 0) return input_error(file + ": parse errors (--strict)");
  return ExitCode::kOk;
}

ExitCode dca_info(const std::string& file, const std::string& cfg_file,
                  const std::string& calibration_file, const std::string& params_file,
                  bool all_frames) {
  rd::ChirpConfig chirp;
  try {
    chirp = rd::load_chirp_config(cfg_file);
  } catch (const rd::ChirpConfigError& e) {
    std::fprintf(stderr, "mmeloc-radar-info: configuration error: %s\n", e.what());
    return ExitCode::kConfigError;
  }
  const auto calib = mmeloc::geometry::load_calibration(calibration_file);
  const rd::ProcessingParams params = rd::load_processing_params(params_file);
  const rd::Dca1000Layout layout = rd::dca1000_layout(chirp);
  std::optional<rd::Dca1000Reader> reader;
  try {
    reader.emplace(file, layout);
  } catch (const rd::Dca1000Error& e) {
    return input_error(e.what());
  }
  rd::FmcwProcessor chain(chirp, calib.radar, params);
  const rd::ChainFigures& fig = chain.figures();
  fmt::print("{}: DCA1000 raw ADC capture, {}\n", file, layout.describe());
  fmt::print("  frames            {}\n", reader->num_frames());
  fmt::print("  chirp             {:.3f} GHz + {:.3f} MHz/us, B {:.3f} GHz, {} TX slots x {} RX\n",
             chirp.start_frequency_hz * 1e-9, chirp.slope_hz_per_s * 1e-12,
             chirp.bandwidth_hz() * 1e-9, chirp.chirps_per_loop(), chirp.num_rx());
  fmt::print(
      "  range             bin {:.4f} m, max {:.2f} m; velocity bin {:.3f} m/s, max +-{:.2f} m/s\n",
      fig.range_bin_m, fig.max_range_m, fig.velocity_bin_mps, fig.max_velocity_mps);
  rd::RadarCube cube;
  std::size_t total = 0, min_pts = ~std::size_t{0}, max_pts = 0, n = 0;
  while (reader->read_frame(cube)) {
    const auto pts = chain.process(cube);
    const auto prof = chain.range_profile_db();
    const auto peak =
        std::max_element(prof.begin() + fig.min_search_bin, prof.end()) - prof.begin();
    total += pts.size();
    min_pts = std::min(min_pts, pts.size());
    max_pts = std::max(max_pts, pts.size());
    if (all_frames || n < 20) {
      fmt::print("  frame {:>5}: {:>3} points, range-profile peak bin {} ({:.3f} m, {:.1f} dB)\n",
                 cube.frame_number, pts.size(), peak, peak * fig.range_bin_m,
                 prof[static_cast<std::size_t>(peak)]);
    }
    ++n;
  }
  if (n > 20 && !all_frames) fmt::print("  ... {} more frames (--all-frames)\n", n - 20);
  fmt::print("  points            {} total, per frame min {} / mean {:.2f} / max {}\n", total,
             min_pts, static_cast<double>(total) / static_cast<double>(n), max_pts);
  return ExitCode::kOk;
}

}  // namespace

int main(int argc, char** argv) {
  return mmeloc::app::run_main("mmeloc-radar-info", [&] {
    CLI::App cli{"Summarise a TI radar capture: UART TLV stream or DCA1000 raw ADC (.bin)"};
    std::string file, cfg, format = "auto";
    std::string calibration =
        std::string(MMELOC_SOURCE_CONFIG_DIR) + "/calibration/pad_default.yaml";
    std::string params = std::string(MMELOC_SOURCE_CONFIG_DIR) + "/radar/processing_default.yaml";
    bool strict = false, all_frames = false;
    std::size_t max_errors = 50;
    cli.add_option("FILE", file, "capture file")->required();
    cli.add_option("--cfg", cfg, "the .cfg the capture was recorded with (needed for .bin)")
        ->check(CLI::ExistingFile);
    cli.add_option("--format", format, "auto (.bin: DCA1000, else UART) | uart | dca1000")
        ->check(CLI::IsMember({"auto", "uart", "dca1000"}));
    cli.add_option("--calibration", calibration, "calibration YAML (radar antenna layout)")
        ->check(CLI::ExistingFile);
    cli.add_option("--params", params, "processing parameters YAML (host FMCW chain)")
        ->check(CLI::ExistingFile);
    cli.add_flag("--strict", strict, "exit 3 if the UART capture has any parse error");
    cli.add_flag("--all-frames", all_frames, "print every DCA1000 frame");
    cli.add_option("--max-errors", max_errors, "parse errors listed (all are counted)");
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }
    if (!std::filesystem::is_regular_file(file)) return input_error(file + ": no such file");
    if (format == "auto") {
      format = std::filesystem::path(file).extension() == ".bin" ? "dca1000" : "uart";
    }
    if (format == "dca1000") {
      if (cfg.empty()) {
        return input_error(file + ": a DCA1000 capture holds only samples; give its --cfg");
      }
      return dca_info(file, cfg, calibration, params, all_frames);
    }
    return uart_info(file, strict, max_errors);
  });
}
