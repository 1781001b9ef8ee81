// mmeloc-world-sim: the simulated pad's world on DDS. Publishes the drone's ground truth and its
// IMU (what the flight controller would report) from the scenario world model, paced by scenario
// time, until the scenario ends or SIGINT/SIGTERM.
#include "conversions.hpp"
#include "world_sim_params.hpp"

#include "mmeloc/app/main.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/GroundTruthPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/scenario/scenario_config.hpp"
#include "mmeloc/stats/stats.hpp"

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <cmath>
#include <cstdio>

using namespace mmeloc;
// Fast DDS declares a global namespace `dds`; an alias keeps ours unambiguous.
namespace mdds = mmeloc::dds;

int main(int argc, char** argv) {
  return app::run_main("mmeloc-world-sim", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"Publish the simulated pad's ground truth and IMU on DDS"};
    std::string config_file = "config/world-sim/world_sim.yaml";
    std::string scenario_override, pacing_override;
    double duration_override = -1.0;
    mdds::NodeDdsOverrides overrides;
    mdds::SubscriberWait wait;
    bool no_imu = false;
    cli.add_option("--config", config_file, "service YAML");
    cli.add_option("--scenario", scenario_override, "scenario YAML (overrides the config)");
    cli.add_option("--duration", duration_override, "seconds of scenario time to publish");
    cli.add_option("--pacing", pacing_override, "realtime | fast | <rate>");
    mdds::add_node_dds_options(cli, overrides);
    cli.add_flag("--no-imu", no_imu,
                 "ground truth only: the IMU comes from the flight controller (flight-link)");
    mdds::add_subscriber_wait_options(cli, wait);
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    world_sim::Params p = world_sim::load_params(config_file);
    if (!scenario_override.empty()) p.scenario_file = scenario_override;
    if (duration_override >= 0) p.duration_s = duration_override;
    if (!pacing_override.empty()) p.pacing = app::pacing_from_string(pacing_override);
    if (no_imu) p.publish_imu = false;
    overrides.apply(p.dds);

    const scenario::ScenarioConfig scenario = scenario::load_scenario(p.scenario_file);
    const scenario::World world(scenario, p.seed.value_or(scenario.seed));
    const double duration_s = p.duration_s > 0 ? std::min(p.duration_s, world.duration_s())
                                               : world.duration_s();
    const auto end_ns = static_cast<std::int64_t>(std::llround(duration_s * 1e9));
    const auto gt_period_ns = static_cast<std::int64_t>(std::llround(1e9 / p.ground_truth_rate_hz));

    // Publishes small samples only: a small shared-memory segment (Fast DDS keeps all of it
    // resident).
    auto participant_config = p.dds.participant("world-sim");
    participant_config.shm_segment_bytes = mdds::kSmallShmSegmentBytes;
    mdds::Participant participant(participant_config);
    const std::string partition = p.dds.partition();
    auto gt_writer = participant.make_writer<msg::GroundTruthPubSubType>(
        mdds::topics::kGroundTruth, mdds::profiles::kEstimate, partition);
    auto imu_writer = participant.make_writer<msg::ImuSamplePubSubType>(
        mdds::topics::kImu, mdds::profiles::kSensorStream, partition);
    mdds::HealthPublisher health(participant, {.service = "world-sim", .pad_id = p.dds.pad_id, .instance = "world-sim",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)},
                                partition);
    health.add_output(gt_writer);
    health.add_output(imu_writer);
    health.start();
    health.set_status(msg::HEALTH_OK, "publishing " + scenario.name);
    spdlog::info("world-sim: pad {} scenario {} ({:.1f} s), ground truth {:.0f} Hz, IMU {:.0f} Hz",
                 p.dds.pad_id, scenario.name, duration_s, p.ground_truth_rate_hz,
                 world.config().imu.rate_hz);

    const bool heard = p.publish_imu
                           ? mdds::wait_for_subscribers(wait, health, mdds::kSubscriberWaitTimeout,
                                                        shutdown, gt_writer, imu_writer)
                           : mdds::wait_for_subscribers(wait, health, mdds::kSubscriberWaitTimeout,
                                                        shutdown, gt_writer);
    if (!heard) {
      spdlog::warn("world-sim: {} subscriber(s) / {} monitor(s) not matched in time; "
                   "publishing anyway", wait.subscribers, wait.monitors);
    }
    scenario::ImuSimulator imu(world);
    scenario::ImuSample next_imu = imu.next();
    std::int64_t next_gt_ns = 0;
    std::uint64_t gt_seq = 0, imu_seq = 0;
    app::Pacer pacer(p.pacing, app::sim_epoch_from_environment());  // one pad clock
    bool stopped = false;
    while (!stopped) {
      const bool imu_first = p.publish_imu && next_imu.stamp_ns < next_gt_ns;
      const std::int64_t t_ns = imu_first ? next_imu.stamp_ns : next_gt_ns;
      if (t_ns > end_ns) break;
      if (const auto due = pacer.due(t_ns); due && shutdown.wait_until(*due)) {
        stopped = true;
        break;
      }
      const std::int64_t now = stats::monotonic_ns();
      if (imu_first) {
        auto m = world_sim::to_msg(next_imu, world.drone_at_ns(next_imu.stamp_ns).q_WD,
                                   p.dds.pad_id, imu_seq++);
        m.header().t_source_complete_ns(now);
        m.header().t_driver_out_ns(stats::monotonic_ns());
        imu_writer.publish(m);
        next_imu = imu.next();
      } else {
        const scenario::DroneState drone = world.drone_at_ns(next_gt_ns);
        auto m = world_sim::to_msg(world.ground_truth(static_cast<double>(next_gt_ns) * 1e-9),
                                   drone, p.dds.pad_id, gt_seq++);
        m.header().t_source_complete_ns(now);
        m.header().t_driver_out_ns(stats::monotonic_ns());
        gt_writer.publish(m);
        next_gt_ns += gt_period_ns;
      }
      if (shutdown.requested()) stopped = true;
    }
    health.stop();
    std::printf("world-sim: published %llu ground-truth and %llu IMU samples (%s)\n",
                static_cast<unsigned long long>(gt_seq), static_cast<unsigned long long>(imu_seq),
                stopped ? "stopped" : "scenario complete");
    // A restart only for a run cut short by it (`stopped`); a scenario that finished is done.
    return stopped && shutdown.restart_requested() ? app::ExitCode::kRestart
                                                   : app::ExitCode::kOk;
  });
}
