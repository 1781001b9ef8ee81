// mmeloc-test-measurement-feed: test helper for system.optimizer_over_dds. Publishes synthetic,
// noise-free DroneMeasurements of a drone moving on a known straight line about 3.5 m above the
// camera (event box centre from the pinhole model of config/calibration/pad_default.yaml, radar
// range/direction from the radar origin t_ER = (0.06, 0, -0.01), R_ER = I, radar scans at a third
// of the measurement rate with U_E between consecutive scans), optionally one NaN measurement, and
// subscribes to DroneLocation. Exits 0 only when every valid measurement produced a location and
// the last location is within --tolerance of the truth at its stamp, and, with --silence S, when
// the predictions the optimizer publishes after the feed stops follow the line (the constant-
// velocity prediction of a straight line is the line), carry growing covariance and end in
// exactly one Lost output.
#include <CLI/CLI.hpp>
#include <Eigen/Core>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <mutex>
#include <vector>
#include <thread>

#include "mmeloc/dds/participant.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/DroneMeasurementPubSubTypes.h"
#include "mmeloc/stats/stats.hpp"

namespace mdds = mmeloc::dds;
namespace msg = mmeloc::msg;

namespace {

constexpr double kFx = 1471.9, kFy = 1471.9, kCx = 640.0, kCy = 360.0;
const Eigen::Vector3d kT_ER{0.06, 0.0, -0.01};
const Eigen::Vector3d kP0{-0.30, 0.20, 3.50};    // [m] truth at t = 0, frame E
const Eigen::Vector3d kVel{0.40, -0.20, -0.10};  // [m/s] frame E
constexpr std::int64_t kT0Ns = 1'000'000'000;    // [ns] pad clock of the first measurement
constexpr std::uint32_t kTranslationValid = 16;  // tracker flag bit (see the optimizer node)

Eigen::Vector3d truth(std::int64_t stamp_ns) {
  return kP0 + kVel * (static_cast<double>(stamp_ns - kT0Ns) * 1e-9);
}

double trace(const msg::DroneLocation& l) {
  return l.covariance_W()[0] + l.covariance_W()[4] + l.covariance_W()[8];
}

// The predictions after the last measurement `last`: stamps after it and increasing; positions on
// the truth line (within the tolerance plus 5 cm per second of extrapolation, for the velocity
// estimate's error); covariance growing; exactly one Lost, the last one, both modalities stale
// before it. Prints the prediction rate (not asserted: the machine is shared).
bool check_predictions(const std::vector<msg::DroneLocation>& predicted,
                       const msg::DroneLocation& last, double tolerance_m) {
  auto fail = [](const char* what, std::size_t k) {
    std::fprintf(stderr, "measurement-feed: prediction %zu: %s\n", k, what);
    return false;
  };
  if (predicted.size() < 3) return fail("fewer than 3 predictions after the feed", predicted.size());
  std::int64_t previous_stamp = last.header().stamp_ns();
  double previous_trace = trace(last);
  double worst = 0.0;
  for (std::size_t k = 0; k < predicted.size(); ++k) {
    const auto& p = predicted[k];
    const bool is_last = k + 1 == predicted.size();
    if (p.header().stamp_ns() <= previous_stamp) return fail("stamp not increasing", k);
    if ((p.status() == msg::LOCATION_LOST) != is_last) return fail("Lost is not exactly the last", k);
    if (is_last) break;  // Lost carries the last estimate, not a prediction
    const double dt = static_cast<double>(p.header().stamp_ns() - last.header().stamp_ns()) * 1e-9;
    const Eigen::Vector3d t_ED{p.t_ED()[0], p.t_ED()[1], p.t_ED()[2]};
    const double error = (t_ED - truth(p.header().stamp_ns())).norm();
    worst = std::max(worst, error);
    if (!(error <= tolerance_m + 0.05 * dt)) return fail("off the line", k);
    if (!(trace(p) >= previous_trace)) return fail("covariance shrank", k);
    previous_stamp = p.header().stamp_ns();
    previous_trace = trace(p);
  }
  const auto& before_lost = predicted[predicted.size() - 2];
  if (before_lost.status() != msg::LOCATION_DEGRADED) {
    return fail("last prediction before Lost is not Degraded", predicted.size() - 2);
  }
  const double span_s =
      static_cast<double>(before_lost.header().stamp_ns() - last.header().stamp_ns()) * 1e-9;
  std::printf(
      "measurement-feed: %zu predictions over %.3f s (%.0f Hz), worst error %.4f m, final "
      "covariance trace %.3g m^2, then Lost\n",
      predicted.size(), span_s, static_cast<double>(predicted.size() - 1) / span_s, worst,
      trace(before_lost));
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"Publish synthetic DroneMeasurements and check the DroneLocations"};
  std::string pad = "T4", profile{mdds::profiles::kParticipantLocal};
  int domain = 0, count = 300, nan_at = -1;
  double rate_hz = 150.0, tolerance_m = 0.05, wait_s = 10.0, settle_s = 1.0, silence_s = 0.0;
  cli.add_option("--pad", pad, "pad id");
  cli.add_option("--domain", domain, "DDS domain id");
  cli.add_option("--participant-profile", profile, "participant profile");
  cli.add_option("--count", count, "valid measurements to publish");
  cli.add_option("--rate", rate_hz, "[Hz] measurement rate");
  cli.add_option("--nan-at", nan_at, "also publish one NaN measurement before this index");
  cli.add_option("--tolerance", tolerance_m, "[m] largest error of the last location");
  cli.add_option("--wait", wait_s, "[s] to wait for the optimizer to match / answer");
  cli.add_option("--settle", settle_s,
                 "[s] pause after matching: the far side's discovery can lag ours, and a sample "
                 "written before it completes is lost");
  cli.add_option("--silence", silence_s,
                 "[s] after the feed, listen this long and check the optimizer's predictions "
                 "(must exceed its lost timeout); 0 = do not");
  CLI11_PARSE(cli, argc, argv);

  try {
    const std::string partition = mdds::pad_partition(pad);
    mdds::Participant participant(
        {.profile = profile, .domain_id = domain, .name = pad + "/test-measurement-feed"});
    auto writer = participant.make_writer<msg::DroneMeasurementPubSubType>(
        mdds::topics::kDroneMeasurement, mdds::profiles::kEstimate, partition);
    std::mutex mutex;
    msg::DroneLocation last;                    // newest location for a measurement
    std::vector<msg::DroneLocation> predicted;  // window 0: no measurement, since `last`
    std::uint64_t received = 0;
    auto reader = participant.make_reader<msg::DroneLocationPubSubType>(
        mdds::topics::kDroneLocation, mdds::profiles::kEstimate, partition,
        [&](const msg::DroneLocation& l, const mdds::SampleMeta&) {
          std::lock_guard<std::mutex> lock(mutex);
          if (l.window_size() == 0) {
            predicted.push_back(l);
          } else {  // predictions published during a stall of the feed itself do not count
            predicted.clear();
            last = l;
            ++received;
          }
        });
    const auto wait =
        std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::duration<double>(wait_s));
    if (!writer.wait_for_matched(1, wait) || !reader.wait_for_matched(1, wait)) {
      std::fprintf(stderr, "measurement-feed: optimizer not matched after %.0f s\n", wait_s);
      return 1;
    }
    std::this_thread::sleep_for(std::chrono::duration<double>(settle_s));

    const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(1.0 / rate_hz));
    const auto period_ns = period.count();
    auto next = std::chrono::steady_clock::now();
    std::uint64_t seq = 0;
    Eigen::Vector3d previous_scan_E = Eigen::Vector3d::Zero();
    std::int64_t radar_stamp_ns = 0;
    msg::DroneMeasurement m;
    for (int k = 0; k < count; ++k) {
      const std::int64_t stamp = kT0Ns + k * period_ns;
      if (k == nan_at) {  // corrupt sample between two valid ones: must be skipped
        msg::DroneMeasurement bad = m;
        bad.header().seq(seq++);
        bad.header().stamp_ns(stamp - period_ns / 2);
        bad.event_stamp_ns(stamp - period_ns / 2);
        bad.box_cx(std::numeric_limits<float>::quiet_NaN());
        bad.radar_distance(std::numeric_limits<double>::quiet_NaN());
        writer.publish(bad);
      }
      const Eigen::Vector3d P_E = truth(stamp);
      m = msg::DroneMeasurement{};
      m.header().pad_id(pad);
      m.header().frame_id("E");
      m.header().stamp_ns(stamp);
      m.header().seq(seq++);
      const std::int64_t now = mmeloc::stats::monotonic_ns();
      m.header().t_source_complete_ns(now);
      m.header().t_driver_out_ns(now);
      m.header().t_tracker_in_ns(now);
      m.track_id(7);
      m.box_cx(static_cast<float>(kFx * P_E.x() / P_E.z() + kCx));
      m.box_cy(static_cast<float>(kFy * P_E.y() / P_E.z() + kCy));
      m.box_width(60.0f);
      m.box_height(60.0f);
      m.event_stamp_ns(stamp);
      std::uint32_t flags = msg::MEASUREMENT_EVENT_VALID;
      if (k % 3 == 0) {  // a new radar scan
        const Eigen::Vector3d P_R = P_E - kT_ER;
        const double D = P_R.norm();
        const Eigen::Vector3d v = P_R / D;
        flags |= msg::MEASUREMENT_RADAR_VALID;
        m.radar_distance(D);
        m.radar_direction({v.x(), v.y(), v.z()});
        if (k > 0) {
          const Eigen::Vector3d U = P_E - previous_scan_E;
          m.radar_translation_E({U.x(), U.y(), U.z()});
          flags |= kTranslationValid;
        }
        previous_scan_E = P_E;
        radar_stamp_ns = stamp;
        m.radar_stamp_ns(radar_stamp_ns);
        m.radar_point_count(5);
        m.association_score(0.9f);
      }
      m.confidence(0.9f);
      m.flags(flags);
      m.header().t_tracker_out_ns(mmeloc::stats::monotonic_ns());
      if (!writer.publish(m)) {
        std::fprintf(stderr, "measurement-feed: publish failed at %d\n", k);
        return 1;
      }
      next += period;
      std::this_thread::sleep_until(next);
    }

    const auto deadline = std::chrono::steady_clock::now() + wait;
    for (;;) {
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (received >= static_cast<std::uint64_t>(count)) break;
      }
      if (std::chrono::steady_clock::now() > deadline) {
        std::fprintf(stderr, "measurement-feed: %llu of %d locations received\n",
                     static_cast<unsigned long long>(received), count);
        return 1;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    if (silence_s > 0) std::this_thread::sleep_for(std::chrono::duration<double>(silence_s));
    std::lock_guard<std::mutex> lock(mutex);
    const Eigen::Vector3d t_ED{last.t_ED()[0], last.t_ED()[1], last.t_ED()[2]};
    const Eigen::Vector3d expected = truth(last.header().stamp_ns());
    const double error = (t_ED - expected).norm();
    const bool stamps_ok =
        last.header().t_optimizer_in_ns() > 0 &&
        last.header().t_optimizer_out_ns() >= last.header().t_optimizer_in_ns() &&
        last.header().t_source_complete_ns() > 0 && last.header().t_tracker_out_ns() > 0;
    std::printf(
        "measurement-feed: %d measurements sent, %llu locations received; last seq %llu status %d "
        "t_ED (%.4f %.4f %.4f) truth (%.4f %.4f %.4f) error %.4f m, window %u, %u us\n",
        count, static_cast<unsigned long long>(received),
        static_cast<unsigned long long>(last.header().seq()), static_cast<int>(last.status()),
        t_ED.x(), t_ED.y(), t_ED.z(), expected.x(), expected.y(), expected.z(), error,
        last.window_size(), last.solve_time_us());
    if (!stamps_ok) {
      std::fprintf(stderr, "measurement-feed: stage stamps missing in the last location\n");
      return 1;
    }
    if (last.header().stamp_ns() != kT0Ns + (count - 1) * period_ns) {
      std::fprintf(stderr, "measurement-feed: last location is not for the last measurement\n");
      return 1;
    }
    if (!(error <= tolerance_m) || last.status() != msg::LOCATION_TRACKING) {
      std::fprintf(stderr, "measurement-feed: FAIL (error %.4f m, tolerance %.4f m)\n", error,
                   tolerance_m);
      return 1;
    }
    if (silence_s > 0) return check_predictions(predicted, last, tolerance_m) ? 0 : 1;
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "measurement-feed: %s\n", e.what());
    return 1;
  }
}
