// mmeloc-recorder: records every mmE-Loc topic of one pad, several or all into SQLite bags, and
// reads them back: `record`, `info`, `replay`, `export` (MCAP, TUM, trajectory CSV, any topic as
// CSV). Exit codes: 0 ok, 1 runtime error (e.g. disk full), 2 command line or configuration,
// 3 unusable recording.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"
#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace node = mmeloc::recorder_node;

int main(int argc, char** argv) {
  return app::run_main("mmeloc-recorder", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"Record, inspect, replay and export mmE-Loc recordings"};
    cli.require_subcommand(1);

    // DDS identity shared by record and replay.
    std::string pad_file = "config/pads/pad_A.yaml";
    int domain_override = -1;
    std::string profile_override;
    auto add_dds = [&](CLI::App* sub) {
      sub->add_option("--pad-config", pad_file, "pad YAML (DDS domain, QoS file, participant)");
      sub->add_option("--domain", domain_override, "DDS domain id (overrides the pad file)")
          ->check(CLI::Range(0, 232));
      sub->add_option("--participant-profile", profile_override,
                      "participant profile (overrides the pad file)");
    };

    auto* record = cli.add_subcommand("record", "record topics into a bag");
    std::string config_file = "config/recorder/recorder.yaml";
    node::RecordOptions ro;
    std::vector<std::string> pads_override, topics_override;
    std::int64_t max_page_count = 0;
    record->add_option("--config", config_file, "recorder YAML");
    record->add_option("-o,--output", ro.output, "bag file to create")->required();
    record->add_option("--duration", ro.duration_s, "seconds to record (0 = until signalled)")
        ->check(CLI::Range(0.0, 1e9));
    record->add_option("--pads", pads_override, "pad ids or '*' (overrides the config)");
    record->add_option("--topics", topics_override, "topics (overrides the config)");
    record->add_option("--max-page-count", max_page_count,
                       "SQLite page limit per file, pages of 64 KiB (simulates a small disk)")
        ->check(CLI::Range(std::int64_t{1}, std::int64_t{1} << 40));
    add_dds(record);
    std::string security_dir;
    record->add_option("--security-dir", security_dir,
                       "DDS Security: folder of make-certs.sh's files (identity airport/recorder)")
        ->check(CLI::ExistingDirectory);

    auto* info = cli.add_subcommand("info", "topics, types, counts, duration, rates, gaps");
    std::vector<std::string> info_files;
    info->add_option("files", info_files, "recordings")->required();

    auto* replay = cli.add_subcommand("replay", "publish a recording onto DDS");
    node::ReplayOptions po;
    replay->add_option("files", po.files, "recordings, played in order")->required();
    replay->add_option("--rate", po.rate, "realtime | fast | <factor> (e.g. 0.5)");
    replay->add_option("--topics", po.topics, "only these topics");
    replay->add_option("--pads", po.pads, "only these pads");
    replay->add_option("--remap-pad", po.remap_pad, "publish into this pad id instead");
    replay->add_flag("--restamp", po.restamp,
                     "stand in for the drivers: source and driver stage stamps = publication "
                     "time, later stages cleared (latency of the pipeline on replayed data)");
    replay->add_option("--wait-subscribers", po.wait_subscribers,
                       "wait until every topic has this many subscribers")
        ->check(CLI::Range(0, 1000));
    replay->add_option("--wait-timeout", po.wait_timeout_s, "seconds to wait for subscribers")
        ->check(CLI::Range(0.0, 3600.0));
    replay->add_option("--start-delay", po.start_delay_s,
                       "seconds between the subscribers matching and the first sample")
        ->check(CLI::Range(0.0, 3600.0));
    add_dds(replay);

    auto* exp = cli.add_subcommand("export", "export as MCAP, TUM, trajectory CSV or CSV");
    node::ExportOptions eo;
    exp->add_option("file", eo.file, "recording")->required();
    exp->add_option("--format", eo.format, "mcap | tum | trajectory-csv | csv")
        ->required()
        ->check(CLI::IsMember({"mcap", "tum", "trajectory-csv", "csv"}));
    exp->add_option("-o,--output", eo.output, "file to write")->required();
    exp->add_option("--topics", eo.topics, "topics (tum / trajectory-csv: one)");
    exp->add_option("--pads", eo.pads, "pads");

    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    auto load_dds = [&] {
      mdds::NodeDdsConfig d = mdds::load_node_dds_config(pad_file);
      if (domain_override >= 0) d.domain_id = domain_override;
      if (!profile_override.empty()) d.participant_profile = profile_override;
      return d;
    };

    if (*record) {
      ro.params = recorder::load_params(config_file);
      if (!pads_override.empty()) ro.params.record.pads = pads_override;
      if (!topics_override.empty()) ro.params.record.topics = topics_override;
      if (max_page_count > 0) ro.max_page_count = max_page_count;
      ro.dds = load_dds();
      if (!security_dir.empty()) ro.dds.security_dir = security_dir;
      return node::run_record(ro, shutdown);
    }
    if (*info) return node::run_info(info_files);
    if (*replay) {
      po.dds = load_dds();
      return node::run_replay(po, shutdown);
    }
    return node::run_export(eo);
  });
}
