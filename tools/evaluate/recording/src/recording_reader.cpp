#include "mmeloc/evaluate/recording_reader.hpp"

#include <algorithm>
#include <set>
#include <stdexcept>

#include "mmeloc/dds/topics.hpp"
#include "mmeloc/msg/DroneLocationPubSubTypes.h"
#include "mmeloc/msg/GroundTruthPubSubTypes.h"
#include "mmeloc/msg/ServiceHealthPubSubTypes.h"
#include "mmeloc/msg/cdr_decode.hpp"
#include "mmeloc/recorder/recording.hpp"

namespace mmeloc::evaluate {
namespace {

namespace topics = mmeloc::dds::topics;

bool has_position(msg::LocationStatus s) {
  return s != msg::LocationStatus::LOCATION_INITIALISING &&
         s != msg::LocationStatus::LOCATION_LOST;
}

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

}  // namespace

std::vector<std::string> recorded_pads(const std::filesystem::path& recording) {
  const recorder::Recording bag(recording);
  std::set<std::string> pads;
  for (const auto& t : bag.topics()) {
    if (t.name == topics::kDroneLocation && t.message_count > 0) pads.insert(t.pad);
  }
  return {pads.begin(), pads.end()};
}

RecordedRun read_recorded_run(const std::filesystem::path& recording, const std::string& pad_in) {
  const std::string where = "recording " + recording.string();
  std::unique_ptr<recorder::Recording> bag;
  try {
    bag = std::make_unique<recorder::Recording>(recording);
  } catch (const std::exception& e) {
    throw std::runtime_error(where + ": " + e.what());
  }
  std::set<std::string> pads;
  for (const auto& t : bag->topics()) {
    if (t.name == topics::kDroneLocation && t.message_count > 0) pads.insert(t.pad);
  }
  std::string pad = pad_in;
  if (pad.empty()) {
    if (pads.empty()) throw std::runtime_error(where + ": no DroneLocation was recorded");
    if (pads.size() > 1) {
      throw std::runtime_error(where + ": DroneLocation of several pads (" +
                               joined({pads.begin(), pads.end()}) + "); choose one with --pad");
    }
    pad = *pads.begin();
  } else if (pads.count(pad) == 0) {
    throw std::runtime_error(where + ": no DroneLocation of pad " + pad + " (pads with it: " +
                             (pads.empty() ? std::string("none") : joined({pads.begin(), pads.end()})) +
                             ")");
  }

  RecordedRun run;
  run.source = recording.string();
  run.pad = pad;
  std::set<std::int64_t> topic_ids;
  for (const auto& t : bag->topics()) {
    if (t.pad != pad) continue;
    run.topic_messages[t.name] += t.message_count;
    topic_ids.insert(t.id);
  }
  for (const auto& g : bag->gaps()) {
    if (topic_ids.count(g.topic_id) != 0) run.missing += g.missing;
  }

  recorder::ReadFilter filter;
  filter.pads = {pad};
  filter.topics = {std::string(topics::kDroneLocation), std::string(topics::kGroundTruth),
                   std::string(topics::kHealth)};
  msg::DroneLocation loc;
  msg::GroundTruth gt;
  msg::ServiceHealth health;
  bag->for_each(filter, [&](const recorder::TopicRecord& t, const recorder::MessageOut& m) {
    if (t.name == topics::kDroneLocation) {
      if (!msg::decode_cdr<msg::DroneLocationPubSubType>(m.data, loc)) {
        ++run.undecodable;
        return true;
      }
      RecordedLocation r;
      const msg::Header& h = loc.header();
      r.stamp_ns = h.stamp_ns();
      r.p_W = {loc.p_W()[0], loc.p_W()[1], loc.p_W()[2]};
      r.has_position = has_position(loc.status()) && r.p_W.allFinite();
      r.stages = {h.t_source_complete_ns(), h.t_driver_out_ns(),    h.t_tracker_in_ns(),
                  h.t_tracker_out_ns(),     h.t_optimizer_in_ns(), h.t_optimizer_out_ns()};
      run.locations.push_back(r);
    } else if (t.name == topics::kGroundTruth) {
      if (!msg::decode_cdr<msg::GroundTruthPubSubType>(m.data, gt)) {
        ++run.undecodable;
        return true;
      }
      run.truth.push_back({gt.header().stamp_ns(), {gt.p_W()[0], gt.p_W()[1], gt.p_W()[2]}});
    } else {
      if (!msg::decode_cdr<msg::ServiceHealthPubSubType>(m.data, health)) {
        ++run.undecodable;
        return true;
      }
      run.health.push_back({health.instance().to_string(), health.header().stamp_ns(),
                            static_cast<double>(health.cpu_cores()), health.rss_bytes(),
                            health.peak_rss_bytes()});
    }
    return true;
  });
  if (run.truth.empty()) {
    throw std::runtime_error(where + ": no GroundTruth of pad " + pad +
                             " (a simulated run records it; for a real pad, evaluate against a "
                             "TUM file with `mmeloc-evaluate files`)");
  }
  // Arrival order is not stamp order across writers' retransmissions: sort the truth, and drop
  // exact duplicates so that the alignment's increasing-stamp precondition holds.
  std::stable_sort(run.truth.begin(), run.truth.end(),
                   [](const auto& a, const auto& b) { return a.stamp_ns < b.stamp_ns; });
  run.truth.erase(std::unique(run.truth.begin(), run.truth.end(),
                              [](const auto& a, const auto& b) { return a.stamp_ns == b.stamp_ns; }),
                  run.truth.end());
  return run;
}

}  // namespace mmeloc::evaluate
