// mmeloc-optimizer: GAJO (services/optimizer/core) on DDS. Subscribes the tracker's
// DroneMeasurement and the drone's ImuSample, publishes one DroneLocation per measurement.
// A measurement or IMU sample with a NaN or absurd value is counted, logged and skipped. When
// measurements stop, a timer thread keeps the output flowing with predictions (PredictionTimer)
// until the track is Lost.
#include "mmeloc/app/main.hpp"

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <mutex>
#include <thread>

#include "conversions.hpp"
#include "mmeloc/dds/health_publisher.hpp"
#include "mmeloc/dds/node_cli.hpp"
#include "mmeloc/dds/node_config.hpp"
#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/shutdown_signal.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/geometry/calibration.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/msg/ImuSamplePubSubTypes.h"
#include "mmeloc/optimizer/gajo.hpp"
#include "mmeloc/optimizer/params.hpp"
#include "mmeloc/optimizer/prediction_timer.hpp"
#include "mmeloc/stats/stats.hpp"

using namespace mmeloc;
namespace mdds = mmeloc::dds;  // Fast DDS declares a global namespace `dds`
namespace opt = mmeloc::optimizer;

int main(int argc, char** argv) {
  return app::run_main("mmeloc-optimizer", [&] {
    mdds::ShutdownSignal shutdown;  // first: blocks the signals before any DDS thread starts

    CLI::App cli{"Locate the drone (GAJO) from the tracker's measurements and the IMU on DDS"};
    std::string config_file = "config/optimizer/optimizer.yaml";
    std::string pad_file = "config/pads/pad_A.yaml";
    std::string calibration_file = "config/calibration/pad_default.yaml";
    mdds::NodeDdsOverrides overrides;
    cli.add_option("--config", config_file, "optimizer YAML (GAJO parameters)");
    cli.add_option("--pad-config", pad_file, "pad YAML (DDS domain, pad id, QoS file)");
    cli.add_option("--calibration", calibration_file, "pad calibration YAML");
    mdds::add_node_dds_options(cli, overrides);
    try {
      cli.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
      return static_cast<app::ExitCode>(cli.exit(e) == 0 ? 0 : 2);
    }

    const opt::Params params = opt::load_params(config_file);
    const geometry::Calibration calibration = geometry::load_calibration(calibration_file);
    mdds::NodeDdsConfig dds_cfg = mdds::load_node_dds_config(pad_file);
    overrides.apply(dds_cfg);
    const std::string partition = dds_cfg.partition();

    // State shared by the listener threads; declared before the readers so that it outlives
    // them (a reader's destructor waits for its listener calls).
    std::mutex mutex;  // guards gajo, timer, location, seq
    opt::Gajo gajo(params, calibration);
    opt::PredictionTimer timer(params.output);
    msg::DroneLocation location;
    std::uint64_t seq = 0;
    std::atomic<std::uint64_t> measurements_in{0}, locations_out{0}, predictions_out{0},
        skipped{0}, imu_in{0};

    // Publishes small samples only: a small shared-memory segment (Fast DDS keeps all of it
    // resident).
    auto participant_config = dds_cfg.participant("optimizer");
    participant_config.shm_segment_bytes = mdds::kSmallShmSegmentBytes;
    mdds::Participant participant(participant_config);
    auto writer = participant.make_writer<msg::DroneLocationPubSubType>(
        mdds::topics::kDroneLocation, mdds::profiles::kEstimate, partition);
    mdds::HealthPublisher health(
        participant, {.service = "optimizer", .pad_id = dds_cfg.pad_id, .instance = "optimizer",
         .on_handshake_stalled = mdds::restart_on_stalled_handshake(shutdown)},
        partition);

    // Publishes `out` (caller holds `mutex`); `input` is the triggering measurement's header.
    auto publish = [&](const opt::Location& out, const msg::Header& input, std::int64_t t_in) {
      opt::to_msg(out, input, dds_cfg.pad_id, seq, location);
      location.header().t_optimizer_in_ns(t_in);
      const std::int64_t t_out = stats::monotonic_ns();
      location.header().t_optimizer_out_ns(t_out);
      timer.on_output(out.status, t_out);
      if (!writer.publish(location)) {
        health.count_error();
        return false;
      }
      ++seq;
      return true;
    };

    auto measurement_reader = participant.make_reader<msg::DroneMeasurementPubSubType>(
        mdds::topics::kDroneMeasurement, mdds::profiles::kEstimate, partition,
        [&](const msg::DroneMeasurement& in, const mdds::SampleMeta&) {
          const std::int64_t t_in = stats::monotonic_ns();
          measurements_in.fetch_add(1, std::memory_order_relaxed);
          opt::Measurement m;
          if (const std::string why = opt::from_msg(in, m); !why.empty()) {
            skipped.fetch_add(1, std::memory_order_relaxed);
            health.count_skip();
            spdlog::warn("optimizer: measurement seq {} skipped: {}", in.header().seq(), why);
            return;
          }
          std::lock_guard<std::mutex> lock(mutex);
          timer.on_measurement(m.stamp_ns, t_in);
          if (publish(gajo.feed_measurement(m), in.header(), t_in)) {
            locations_out.fetch_add(1, std::memory_order_relaxed);
          }
        });
    auto imu_reader = participant.make_reader<msg::ImuSamplePubSubType>(
        mdds::topics::kImu, mdds::profiles::kSensorStream, partition,
        [&](const msg::ImuSample& in, const mdds::SampleMeta&) {
          opt::ImuSample s;
          std::string why;
          if (!opt::from_msg(in, s, why)) {
            skipped.fetch_add(1, std::memory_order_relaxed);
            health.count_skip();
            spdlog::warn("optimizer: IMU seq {} skipped: {}", in.header().seq(), why);
            return;
          }
          imu_in.fetch_add(1, std::memory_order_relaxed);
          std::lock_guard<std::mutex> lock(mutex);
          gajo.feed_imu(s);
        });

    health.add_input(measurement_reader);
    health.add_input(imu_reader);
    health.add_output(writer);
    health.start();
    health.set_status(msg::HEALTH_OK, "running");

    // Predictions while measurements are missing: polls at the prediction period.
    std::jthread prediction_thread([&](std::stop_token stop) {
      const msg::Header no_input{};  // a prediction has no triggering measurement
      // A fixed schedule (not sleep-per-tick) so that the rate does not drift below the target.
      const auto period = std::chrono::nanoseconds(timer.period_ns());
      auto next = std::chrono::steady_clock::now();
      while (!stop.stop_requested()) {
        next += period;
        std::this_thread::sleep_until(next);
        if (std::chrono::steady_clock::now() - next > 10 * period) {
          next = std::chrono::steady_clock::now();  // after a long stall: no burst of catch-ups
        }
        std::lock_guard<std::mutex> lock(mutex);
        const std::int64_t now = stats::monotonic_ns();
        const auto stamp = timer.due(now);
        if (!stamp) continue;
        const opt::Location out = gajo.predict(*stamp);
        if (publish(out, no_input, now)) {
          predictions_out.fetch_add(1, std::memory_order_relaxed);
          if (out.status == opt::Status::Lost) {
            spdlog::warn("optimizer: no measurement for {:.2f} s: track lost",
                         params.modalities.lost_timeout_s);
          }
        }
      }
    });

    shutdown.wait();

    prediction_thread.request_stop();
    prediction_thread.join();
    health.stop();
    // Delete the readers (no callback runs after this) so that the counts below are final.
    measurement_reader = {};
    imu_reader = {};
    std::printf(
        "optimizer: %llu measurements in, %llu locations out, %llu skipped, "
        "%llu predictions, %llu IMU samples (stopped by signal %d)\n",
        static_cast<unsigned long long>(measurements_in.load()),
        static_cast<unsigned long long>(locations_out.load()),
        static_cast<unsigned long long>(skipped.load()),
        static_cast<unsigned long long>(predictions_out.load()),
        static_cast<unsigned long long>(imu_in.load()), shutdown.signal_number());
    return shutdown.restart_requested() ? app::ExitCode::kRestart : app::ExitCode::kOk;
  });
}
