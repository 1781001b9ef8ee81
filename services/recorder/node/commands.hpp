#pragma once
// The sub-commands of mmeloc-recorder.

#include <optional>
#include <string>
#include <vector>

#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/recorder/params.hpp"

namespace mmeloc::recorder_node {

struct RecordOptions {
  recorder::Params params;
  dds::NodeDdsConfig dds;  ///< domain, QoS file, participant profile (pad id unused)
  std::string output;      ///< bag file (with splitting: the stem of the numbered files)
  double duration_s = 0;   ///< [s] 0 = until SIGINT / SIGTERM
  std::optional<std::int64_t> max_page_count;  ///< SQLite page limit per file (tests)
};
app::ExitCode run_record(const RecordOptions& options, dds::ShutdownSignal& shutdown);

app::ExitCode run_info(const std::vector<std::string>& files);

struct ReplayOptions {
  std::vector<std::string> files;  ///< played one after the other
  dds::NodeDdsConfig dds;
  std::string rate = "realtime";  ///< realtime | fast | <factor>
  std::vector<std::string> topics, pads;
  std::string remap_pad;          ///< publish into this pad (partition and Header.pad_id)
  /// Stand in for the drivers: each sample's stage stamps set as a driver's at its publication
  /// (recorder::restamp_stages), so the pipeline's latency is measured downstream of the replay.
  bool restamp = false;
  int wait_subscribers = 0;       ///< wait until every writer has this many readers
  double wait_timeout_s = 10;
  /// [s] after the subscribers matched, before the first sample: a writer sees a reader before
  /// the reader has seen the writer, and samples sent in between are not received.
  double start_delay_s = 0.5;
};
app::ExitCode run_replay(const ReplayOptions& options, dds::ShutdownSignal& shutdown);

struct ExportOptions {
  std::string file;
  std::string format;  ///< mcap | tum | trajectory-csv | csv
  std::string output;
  std::vector<std::string> topics, pads;
};
app::ExitCode run_export(const ExportOptions& options);

}  // namespace mmeloc::recorder_node
