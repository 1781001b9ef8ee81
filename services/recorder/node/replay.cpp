// `mmeloc-recorder replay`: publishes a recording back onto DDS, byte for byte, with each topic's
// own writer QoS profile, paced by the recorded receive times (real time, a rate, or as fast as
// the reliable subscribers acknowledge), optionally only some topics or pads, optionally into
// another pad (partition and Header.pad_id rewritten), optionally restamped as the drivers would
// (--restamp: the pipeline's latency measured on replayed sensor data).
#include <spdlog/spdlog.h>

#include <cstdio>
#include <algorithm>
#include <map>
#include <thread>

#include "commands.hpp"
#include "mmeloc/app/pacer.hpp"
#include "mmeloc/dds/partition.hpp"
#include "mmeloc/recorder/cdr_header.hpp"
#include "mmeloc/recorder/recording.hpp"
#include "mmeloc/stats/stats.hpp"
#include "topic_catalog.hpp"

namespace mmeloc::recorder_node {

namespace {
namespace mdds = mmeloc::dds;
namespace rec = mmeloc::recorder;
namespace fdds = eprosima::fastdds::dds;
}  // namespace

app::ExitCode run_replay(const ReplayOptions& o, mdds::ShutdownSignal& shutdown) {
  app::PacingParams pacing;
  try {
    pacing = app::pacing_from_string(o.rate);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "mmeloc-recorder: --rate: %s\n", e.what());
    return app::ExitCode::kConfigError;
  }
  if (!o.remap_pad.empty() && !mdds::is_valid_pad_id(o.remap_pad)) {
    std::fprintf(stderr, "mmeloc-recorder: --remap-pad: invalid pad id '%s'\n",
                 o.remap_pad.c_str());
    return app::ExitCode::kConfigError;
  }
  // Every file is checked before anything is published. A split recording (numbered files, given
  // by its first file, directory or base name) is one recording, played file after file.
  std::vector<std::unique_ptr<rec::Recording>> bags;
  try {
    for (const auto& f : o.files) bags.push_back(std::make_unique<rec::Recording>(f));
  } catch (const rec::BagFormatError& e) {
    std::fprintf(stderr, "mmeloc-recorder: %s\n", e.what());
    return app::ExitCode::kInputError;
  }
  for (const auto& bag : bags) {
    std::fputs(bag->describe().c_str(), stdout);
    for (const auto& f : bag->files().missing_files) {
      std::fprintf(stderr, "mmeloc-recorder: warning: %s is missing from the split recording: "
                   "its messages are not replayed\n", f.c_str());
    }
  }
  std::fflush(stdout);

  mdds::Participant participant(o.dds.participant("recorder-replay"));
  struct Out {
    const TopicKind* kind;
    mdds::Writer<RawSample> writer;
    bool reliable;
    std::uint64_t published = 0;
  };
  std::map<std::pair<std::string, std::string>, Out> writers;  // (topic, target pad)
  auto writer_for = [&](const rec::TopicRecord& t) -> Out* {
    const std::string pad = o.remap_pad.empty() ? t.pad : o.remap_pad;
    auto key = std::make_pair(t.name, pad);
    if (auto it = writers.find(key); it != writers.end()) return &it->second;
    const TopicKind* kind = find_kind(t.name);
    if (kind == nullptr || kind->type_name != t.type_name) {
      spdlog::warn("replay: topic {} of type {} is not an mmE-Loc topic of this build; skipped",
                   t.name, t.type_name);
      return nullptr;
    }
    if (!mdds::is_valid_pad_id(pad)) {
      spdlog::warn("replay: topic {} has no valid pad id ('{}'); skipped", t.name, pad);
      return nullptr;
    }
    Out out{kind, kind->make_writer(participant, mdds::pad_partition(pad)),
            kind->writer_profile != mdds::profiles::kSensorStream &&
                kind->writer_profile != mdds::profiles::kSensorStreamLarge};
    return &writers.emplace(key, std::move(out)).first->second;
  };

  rec::ReadFilter filter;
  filter.topics = o.topics;
  filter.pads = o.pads;
  // Writers first, so that discovery runs while we wait for subscribers.
  for (const auto& bag : bags) {
    for (const auto& t : bag->topics()) {
      if ((filter.topics.empty() ||
           std::find(filter.topics.begin(), filter.topics.end(), t.name) != filter.topics.end()) &&
          (filter.pads.empty() ||
           std::find(filter.pads.begin(), filter.pads.end(), t.pad) != filter.pads.end())) {
        writer_for(t);
      }
    }
  }
  if (o.wait_subscribers > 0) {
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::nanoseconds(static_cast<std::int64_t>(o.wait_timeout_s * 1e9));
    for (auto& [key, out] : writers) {
      if (!out.writer.wait_for_matched(o.wait_subscribers,
                                       deadline - std::chrono::steady_clock::now())) {
        std::fprintf(stderr, "mmeloc-recorder: replay: %s (pad %s) has %d subscriber(s) after "
                     "%.1f s, %d wanted\n", key.first.c_str(), key.second.c_str(),
                     out.writer.counters().matched, o.wait_timeout_s, o.wait_subscribers);
        return app::ExitCode::kRuntimeError;
      }
    }
  }

  if (o.wait_subscribers > 0 &&
      shutdown.wait_for(std::chrono::nanoseconds(static_cast<std::int64_t>(o.start_delay_s * 1e9)))) {
    return app::ExitCode::kOk;
  }
  app::Pacer pacer(pacing);
  std::uint64_t published = 0, failed = 0, skipped = 0;
  RawSample sample;
  for (const auto& bag : bags) {
    bag->for_each(filter, [&](const rec::TopicRecord& t, const rec::MessageOut& m) {
      if (shutdown.requested()) return false;
      Out* out = writer_for(t);
      if (out == nullptr) {
        ++skipped;
        return true;
      }
      if (auto due = pacer.due(m.receive_ns)) {
        if (shutdown.wait_until(*due)) return false;
      }
      sample.bytes.assign(m.data.begin(), m.data.end());
      if (!o.remap_pad.empty() && !out->kind->remap_pad(sample.bytes, o.remap_pad)) {
        ++skipped;
        return true;
      }
      if (o.restamp && !rec::restamp_stages(sample.bytes, stats::monotonic_ns())) {
        ++skipped;
        return true;
      }
      if (out->writer.publish(sample)) {
        ++published;
        ++out->published;
      } else {
        ++failed;
      }
      // As fast as the subscribers take it: a reliable writer keeps only its last few samples,
      // so wait for the acknowledgements before its history would overwrite unread ones.
      if (pacing.mode == app::PacingParams::Mode::kFast && out->reliable &&
          out->published % 4 == 0) {
        out->writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
      }
      return true;
    });
  }
  // Let reliable subscribers receive the last samples before the writers go away.
  bool best_effort = false;
  for (auto& [key, out] : writers) {
    if (out.reliable) {
      out.writer.native()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
    } else {
      best_effort = best_effort || out.published > 0;
    }
  }
  // Best-effort writers are never acknowledged, and large samples leave from an asynchronous
  // publication thread: give the last ones a moment on the wire before the writers are deleted.
  if (best_effort) shutdown.wait_for(std::chrono::milliseconds(300));
  std::printf("replay: %llu messages published, %llu failed, %llu skipped\n",
              static_cast<unsigned long long>(published), static_cast<unsigned long long>(failed),
              static_cast<unsigned long long>(skipped));
  return failed == 0 ? app::ExitCode::kOk : app::ExitCode::kRuntimeError;
}

}  // namespace mmeloc::recorder_node
