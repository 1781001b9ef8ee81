// `mmeloc-recorder info` and `mmeloc-recorder export`. Both take a recording: one file, or a split
// recording (numbered files) given by its first file, its directory or its base name, read as one
// (mmeloc/recorder/recording.hpp); they print which files they read and any gap in the set.
#include <algorithm>
#include <cinttypes>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "csv_rows.hpp"
#include "mmeloc/recorder/mcap_writer.hpp"
#include "mmeloc/recorder/recording.hpp"
#include "mmeloc/recorder/trajectory.hpp"
#include "topic_catalog.hpp"

namespace mmeloc::recorder_node {

namespace {

namespace rec = mmeloc::recorder;

double seconds(std::int64_t ns) { return static_cast<double>(ns) * 1e-9; }

app::ExitCode export_mcap(const rec::Recording& bag, const ExportOptions& o) {
  rec::McapWriter mcap(o.output, "", "mmeloc-recorder");
  std::map<std::string, std::uint16_t> schemas;  // type name -> schema id
  std::map<std::int64_t, std::uint16_t> channels;  // bag topic id -> channel id
  for (const auto& t : bag.topics()) {
    if (!o.topics.empty() && std::find(o.topics.begin(), o.topics.end(), t.name) == o.topics.end())
      continue;
    if (!o.pads.empty() && std::find(o.pads.begin(), o.pads.end(), t.pad) == o.pads.end()) continue;
    auto it = schemas.find(t.type_name);
    if (it == schemas.end()) {
      it = schemas.emplace(t.type_name, mcap.add_schema(t.type_name, "omgidl", t.idl)).first;
    }
    // One channel per topic and pad; the pad is part of the MCAP topic, as the partition is in DDS.
    channels[t.id] = mcap.add_channel(it->second, "/" + t.pad + "/" + t.name, "cdr",
                                      {{"dds_topic", t.name}, {"pad", t.pad}, {"qos_profile", t.qos}});
  }
  rec::ReadFilter filter;
  filter.topics = o.topics;
  filter.pads = o.pads;
  bag.for_each(filter, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
    mcap.add_message(channels.at(t.id), static_cast<std::uint32_t>(m.writer_seq),
                     static_cast<std::uint64_t>(m.receive_ns), static_cast<std::uint64_t>(m.source_ns),
                     m.data);
    return true;
  });
  mcap.finish();
  std::printf("export: %zu channels, %zu schemas, %llu messages -> %s\n", channels.size(),
              schemas.size(), static_cast<unsigned long long>(mcap.message_count()),
              o.output.c_str());
  return app::ExitCode::kOk;
}

/// The one topic (and pad) a trajectory export reads.
bool single_topic(const rec::Recording& bag, const ExportOptions& o, const std::string& fallback,
                  rec::ReadFilter& filter, const TopicKind*& kind) {
  const std::string topic = o.topics.empty() ? fallback : o.topics.front();
  if (o.topics.size() > 1) {
    std::fprintf(stderr, "mmeloc-recorder: export %s: one --topic only\n", o.format.c_str());
    return false;
  }
  kind = find_kind(topic);
  if (kind == nullptr) {
    std::fprintf(stderr, "mmeloc-recorder: export: unknown topic '%s'\n", topic.c_str());
    return false;
  }
  std::vector<std::string> pads;
  for (const auto& t : bag.topics()) {
    if (t.name == topic && (o.pads.empty() ||
                            std::find(o.pads.begin(), o.pads.end(), t.pad) != o.pads.end())) {
      pads.push_back(t.pad);
    }
  }
  if (pads.size() > 1) {
    std::fprintf(stderr, "mmeloc-recorder: export: %s was recorded from %zu pads; choose one with "
                 "--pad\n", topic.c_str(), pads.size());
    return false;
  }
  filter.topics = {topic};
  filter.pads = pads.empty() ? o.pads : pads;
  return true;
}

}  // namespace

/// The files read, on stderr for the exports (their stdout is the summary line), and a warning for
/// every gap in a split set.
static void report_files(const rec::Recording& r, std::FILE* to) {
  std::fputs(r.describe().c_str(), to);
  for (const auto& f : r.files().missing_files) {
    std::fprintf(stderr, "mmeloc-recorder: warning: %s is missing from the split recording: its "
                 "messages are not in the output\n", f.c_str());
  }
}

app::ExitCode run_info(const std::vector<std::string>& files) {
  for (const auto& file : files) {
    try {
      rec::Recording bag(file);
      const auto meta = bag.meta();
      const auto& topics = bag.topics();
      std::int64_t first = 0, last = 0;
      std::uint64_t total = 0, missing = 0, bytes = 0;
      for (const auto& t : topics) {
        if (t.message_count == 0) continue;
        if (total == 0 || t.first_receive_ns < first) first = t.first_receive_ns;
        if (total == 0 || t.last_receive_ns > last) last = t.last_receive_ns;
        total += t.message_count;
        missing += t.missing;
        bytes += t.bytes;
      }
      report_files(bag, stdout);
      for (const auto& [k, v] : meta) std::printf("meta:      %s = %s\n", k.c_str(), v.c_str());
      std::printf("messages:  %llu (%llu B payload)\n", static_cast<unsigned long long>(total),
                  static_cast<unsigned long long>(bytes));
      std::printf("duration:  %.3f s\n", seconds(last - first));
      std::printf("missing:   %llu (sequence gaps and drops)\n\n",
                  static_cast<unsigned long long>(missing));
      std::printf("%-26s %-8s %-32s %10s %10s %12s %8s\n", "topic", "pad", "type", "messages",
                  "rate_hz", "bytes", "missing");
      for (const auto& t : topics) {
        const double span = seconds(t.last_receive_ns - t.first_receive_ns);
        const double rate =
            t.message_count > 1 && span > 0 ? static_cast<double>(t.message_count - 1) / span : 0.0;
        std::printf("%-26s %-8s %-32s %10llu %10.1f %12llu %8llu\n", t.name.c_str(), t.pad.c_str(),
                    t.type_name.c_str(), static_cast<unsigned long long>(t.message_count), rate,
                    static_cast<unsigned long long>(t.bytes),
                    static_cast<unsigned long long>(t.missing));
      }
      const auto gaps = bag.gaps();
      if (!gaps.empty()) {
        std::map<std::string, std::uint64_t> by_reason;
        for (const auto& g : gaps) by_reason[g.reason] += g.missing;
        std::printf("\ngaps:");
        for (const auto& [reason, n] : by_reason)
          std::printf(" %s %llu", reason.c_str(), static_cast<unsigned long long>(n));
        std::printf("\n");
      }
      if (!bag.files().missing_files.empty()) {
        std::printf("\nset gaps:  %zu file(s) missing from the numbered set (listed above)\n",
                    bag.files().missing_files.size());
      }
    } catch (const rec::BagFormatError& e) {
      std::fprintf(stderr, "mmeloc-recorder: %s\n", e.what());
      return app::ExitCode::kInputError;
    }
  }
  return app::ExitCode::kOk;
}

namespace {

/// `mmeloc/drone_location` -> `mmeloc_drone_location.csv`.
std::string csv_file_name(const std::string& topic) {
  std::string name = topic;
  std::replace(name.begin(), name.end(), '/', '_');
  return name + ".csv";
}

/// Every selected topic as CSV with its decoded fields (csv_rows.hpp), after the delivery columns.
/// One topic: into `-o`; several (or `-o` an existing directory): one file per topic in `-o`.
app::ExitCode export_csv(const rec::Recording& bag, const ExportOptions& o) {
  namespace fs = std::filesystem;
  std::vector<std::string> names;
  for (const auto& t : bag.topics()) {
    const bool topic_ok =
        o.topics.empty() || std::find(o.topics.begin(), o.topics.end(), t.name) != o.topics.end();
    const bool pad_ok =
        o.pads.empty() || std::find(o.pads.begin(), o.pads.end(), t.pad) != o.pads.end();
    if (topic_ok && pad_ok && std::find(names.begin(), names.end(), t.name) == names.end()) {
      names.push_back(t.name);
    }
  }
  for (const auto& wanted : o.topics) {
    if (std::find(names.begin(), names.end(), wanted) == names.end()) {
      std::fprintf(stderr, "mmeloc-recorder: export csv: topic '%s' is not in the recording%s\n",
                   wanted.c_str(), o.pads.empty() ? "" : " (for the pads given)");
      return app::ExitCode::kConfigError;
    }
  }
  if (names.empty()) {
    std::fprintf(stderr, "mmeloc-recorder: export csv: nothing selected (no topic of the pads "
                 "given)\n");
    return app::ExitCode::kConfigError;
  }
  std::error_code ec;
  const bool to_dir = fs::is_directory(o.output, ec) || names.size() > 1;
  if (to_dir) {
    fs::create_directories(o.output, ec);
    if (ec) {
      std::fprintf(stderr, "mmeloc-recorder: export csv: cannot create the directory %s (%s); "
                   "several topics go to one file each in it\n", o.output.c_str(),
                   ec.message().c_str());
      return app::ExitCode::kRuntimeError;
    }
  }
  struct Out {
    fs::path path;
    std::ofstream stream;
    bool header = false;
    std::uint64_t rows = 0, messages = 0;
  };
  std::map<std::string, Out> outs;
  for (const auto& name : names) {
    Out& out = outs[name];
    out.path = to_dir ? fs::path(o.output) / csv_file_name(name) : fs::path(o.output);
    out.stream.open(out.path, std::ios::trunc);
    if (!out.stream) {
      std::fprintf(stderr, "mmeloc-recorder: export: cannot create %s\n", out.path.c_str());
      return app::ExitCode::kRuntimeError;
    }
  }
  const std::vector<std::string> delivery = {"topic", "pad", "receive_ns", "source_ns",
                                             "writer_seq", "bytes"};
  rec::ReadFilter filter;
  filter.topics = o.topics;
  filter.pads = o.pads;
  CsvRows cells;
  std::vector<std::string> row;
  std::uint64_t bad = 0;
  bag.for_each(filter, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
    if (!csv_rows(t.type_name, m.data, cells)) {
      ++bad;
      return true;
    }
    Out& out = outs.at(t.name);
    if (!out.header) {
      row = delivery;
      row.insert(row.end(), cells.columns.begin(), cells.columns.end());
      rec::write_csv_row(out.stream, row);
      out.header = true;
    }
    for (const auto& values : cells.rows) {
      row = {t.name, t.pad, std::to_string(m.receive_ns), std::to_string(m.source_ns),
             std::to_string(m.writer_seq), std::to_string(m.data.size())};
      row.insert(row.end(), values.begin(), values.end());
      rec::write_csv_row(out.stream, row);
      ++out.rows;
    }
    ++out.messages;
    return true;
  });
  for (auto& [name, out] : outs) {
    out.stream.close();
    if (!out.stream) {
      std::fprintf(stderr, "mmeloc-recorder: export: cannot write %s\n", out.path.c_str());
      return app::ExitCode::kRuntimeError;
    }
    std::printf("export: %s: %llu messages, %llu rows -> %s\n", name.c_str(),
                static_cast<unsigned long long>(out.messages),
                static_cast<unsigned long long>(out.rows), out.path.c_str());
  }
  if (bad > 0) {
    std::fprintf(stderr, "mmeloc-recorder: export csv: %llu samples did not decode as their "
                 "recorded type\n", static_cast<unsigned long long>(bad));
    return app::ExitCode::kInputError;
  }
  return app::ExitCode::kOk;
}

}  // namespace

app::ExitCode run_export(const ExportOptions& o) {
  try {
    rec::Recording bag(o.file);
    report_files(bag, stderr);
    if (o.format == "mcap") return export_mcap(bag, o);
    if (o.format == "csv") return export_csv(bag, o);
    if (o.format != "tum" && o.format != "trajectory-csv") {
      std::fprintf(stderr, "mmeloc-recorder: export: unknown format '%s'\n", o.format.c_str());
      return app::ExitCode::kConfigError;
    }

    rec::ReadFilter filter;
    const TopicKind* kind = nullptr;
    if (!single_topic(bag, o, "mmeloc/drone_location", filter, kind)) {
      return app::ExitCode::kConfigError;
    }
    if (kind->trajectory_columns.empty()) {
      std::fprintf(stderr, "mmeloc-recorder: export %s: %s is not a trajectory topic (use "
                   "mmeloc/drone_location or mmeloc/ground_truth)\n", o.format.c_str(),
                   kind->topic.c_str());
      return app::ExitCode::kConfigError;
    }
    std::ofstream out(o.output, std::ios::trunc);
    if (!out) {
      std::fprintf(stderr, "mmeloc-recorder: export: cannot create %s\n", o.output.c_str());
      return app::ExitCode::kRuntimeError;
    }
    std::uint64_t rows = 0, bad = 0;
    std::vector<rec::PoseStamped> poses;
    if (o.format == "trajectory-csv") rec::write_csv_row(out, kind->trajectory_columns);
    std::vector<std::uint8_t> bytes;
    bag.for_each(filter, [&](const rec::TopicRecord&, const rec::MessageOut& m) {
      bytes.assign(m.data.begin(), m.data.end());
      if (o.format == "tum") {
        if (auto p = kind->pose(bytes)) poses.push_back(*p);
        else ++bad;
      } else {
        const auto row = kind->trajectory_row(bytes);
        if (row.empty()) ++bad;
        else rec::write_csv_row(out, row), ++rows;
      }
      return true;
    });
    if (o.format == "tum") {
      rec::write_tum(out, poses);
      rows = poses.size();
    }
    out.close();
    if (!out) {
      std::fprintf(stderr, "mmeloc-recorder: export: cannot write %s\n", o.output.c_str());
      return app::ExitCode::kRuntimeError;
    }
    std::printf("export: %llu rows -> %s (%llu samples did not decode)\n",
                static_cast<unsigned long long>(rows), o.output.c_str(),
                static_cast<unsigned long long>(bad));
    return bad == 0 ? app::ExitCode::kOk : app::ExitCode::kInputError;
  } catch (const rec::BagFormatError& e) {
    std::fprintf(stderr, "mmeloc-recorder: %s\n", e.what());
    return app::ExitCode::kInputError;
  }
}

}  // namespace mmeloc::recorder_node
