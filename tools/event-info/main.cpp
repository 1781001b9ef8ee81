// mmeloc-event-info: decodes one event file and prints what it holds, in the terms the real
// recordings' SOURCE.txt checksums use (counts, time range, sums of t, x, y, p, triggers).
// Exit codes: 0 decoded cleanly, 1 bad command line, 2 unreadable or unsupported file,
// 3 decoded but with defects (listed).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <string>

#include "mmeloc/event_driver/event_stats.hpp"
#include "mmeloc/event_driver/file_source.hpp"

namespace ed = mmeloc::event_driver;

namespace {

enum ExitCode : int { kOk = 0, kUsage = 1, kUnreadable = 2, kDefects = 3 };

std::string describe_format(const ed::FileSourceInfo& info) {
  switch (info.format) {
    case ed::FileFormat::kEvt3:
      return info.has_raw_header ? "EVT 3.0 (RAW)" : "EVT 3.0 (bare stream)";
    case ed::FileFormat::kEvt2:
      return info.has_raw_header ? "EVT 2.0 (RAW)" : "EVT 2.0 (bare stream)";
    case ed::FileFormat::kDat:
      return "DAT v2 (CD)";
    case ed::FileFormat::kText:
      return "text (t x y p)";
  }
  return "?";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Decode a Prophesee RAW (EVT 3.0/2.0), DAT or text event file and print checksums"};
  std::string path;
  std::string format_name;
  std::string geometry_text;
  std::int64_t tolerance_us = ed::kDefaultBackwardsToleranceUs;
  app.add_option("file", path, "event file")->required();
  app.add_option("--format", format_name,
                 "force the format: evt3, evt2, dat, text (needed for "
                 "bare EVT streams without a RAW header)");
  app.add_option("--geometry", geometry_text,
                 "sensor size WxH, e.g. 1280x720 (overrides the "
                 "file's; needed for bare EVT streams)");
  app.add_option("--tolerance-us", tolerance_us,
                 "backward time steps up to this many us are not counted as defects")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kOk : kUsage;
  }

  ed::FileSourceOptions options;
  options.backwards_tolerance_us = tolerance_us;
  if (!format_name.empty()) {
    options.format = ed::parse_file_format(format_name);
    if (!options.format) {
      std::fprintf(stderr, "error: unknown --format '%s' (evt3, evt2, dat, text)\n",
                   format_name.c_str());
      return kUsage;
    }
  }
  if (!geometry_text.empty()) {
    options.geometry = ed::parse_geometry(geometry_text);
    if (!options.geometry) {
      std::fprintf(stderr, "error: bad --geometry '%s' (expected WxH)\n", geometry_text.c_str());
      return kUsage;
    }
  }

  auto opened = ed::FileSource::open(path, options);
  if (!opened.source) {
    std::fprintf(stderr, "error: %s\n", opened.error.c_str());
    return kUnreadable;
  }
  ed::FileSource& source = *opened.source;
  ed::StatsSink stats;
  source.read_all(stats);
  if (!source.io_error().empty()) {
    std::fprintf(stderr, "error: %s\n", source.io_error().c_str());
    return kUnreadable;
  }

  const auto& info = source.info();
  const auto& counters = source.counters();
  const ed::Geometry g = source.geometry();
  std::printf("file: %s\n", info.path.c_str());
  std::printf("format: %s\n", describe_format(info).c_str());
  if (g.known()) {
    std::printf("geometry: %ux%u\n", g.width, g.height);
  } else {
    std::printf("geometry: unknown\n");
  }
  std::printf("file_bytes: %llu\n", static_cast<unsigned long long>(info.file_size));
  std::printf("data_offset: %zu\n", info.data_offset);
  std::printf("events: %llu\n", static_cast<unsigned long long>(stats.events));
  std::printf("on: %llu\n", static_cast<unsigned long long>(stats.on));
  std::printf("off: %llu\n", static_cast<unsigned long long>(stats.events - stats.on));
  if (stats.events > 0) {
    std::printf("t_first_us: %lld\n", static_cast<long long>(stats.t_first_us));
    std::printf("t_last_us: %lld\n", static_cast<long long>(stats.t_last_us));
    std::printf("t_min_us: %lld\n", static_cast<long long>(stats.t_min_us));
    std::printf("t_max_us: %lld\n", static_cast<long long>(stats.t_max_us));
    std::printf("x_max: %u\n", stats.x_max);
    std::printf("y_max: %u\n", stats.y_max);
  }
  std::printf("out_of_order_events: %llu\n", static_cast<unsigned long long>(stats.out_of_order));
  std::printf("sum_t_us: %s\n", stats.sum_t.str().c_str());
  std::printf("sum_x: %llu\n", static_cast<unsigned long long>(stats.sum_x));
  std::printf("sum_y: %llu\n", static_cast<unsigned long long>(stats.sum_y));
  std::printf("sum_p: %llu\n", static_cast<unsigned long long>(stats.sum_p));
  std::printf("triggers: %llu\n", static_cast<unsigned long long>(stats.triggers));
  std::printf("triggers_rising: %llu\n", static_cast<unsigned long long>(stats.triggers_rising));
  std::printf("trigger_sum_t_us: %s\n", stats.trigger_sum_t.str().c_str());
  std::printf("trigger_sum_id: %llu\n", static_cast<unsigned long long>(stats.trigger_sum_id));
  std::printf("decode_issues: %llu\n", static_cast<unsigned long long>(counters.total_issues()));
  const std::string issues = counters.describe_issues();
  if (!issues.empty()) std::printf("%s", issues.c_str());
  return counters.total_issues() == 0 ? kOk : kDefects;
}
