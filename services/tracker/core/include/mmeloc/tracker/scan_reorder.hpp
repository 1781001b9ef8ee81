#pragma once
/// @file
/// Radar scans put back in time order with the event slices before CCT takes them. Over DDS the
/// two streams arrive with different delays (an EventPacket is large and the event driver's path
/// longer; on a loaded pad computer the slices lag the scans by tens of milliseconds, now and then
/// by more than 100 ms). CCT judges "the events are silent" by the scan's stamp against the last
/// slice (input.event_timeout_ms) and then tracks on radar alone: a scan taken before the slices
/// of its time would switch a well-seen drone to radar-only tracking. The in-process evaluation
/// feeds both in time order; this buffer gives the node the same order: a scan is released once
/// a slice ending at or after its stamp has been taken, at once while the event stream is stalled
/// (no packet has arrived for input.event_timeout_ms: then the events are silent and CCT tracks
/// on radar), and in any case after `max_hold_ns` of host time (a bound on memory and latency).
/// Measured on a loaded 2-core machine running the whole simulated pad: the simulated camera
/// fell up to 1.6 s behind real time while its packets kept coming; a hold bounded by a fraction
/// of that made CCT see the scans first and lose the radar association for seconds.

#include <cstdint>
#include <deque>
#include <optional>
#include <utility>

namespace mmeloc::tracker {

template <class Scan>
class ScanReorderBuffer {
 public:
  explicit ScanReorderBuffer(std::int64_t max_hold_ns) : max_hold_ns_(max_hold_ns) {}

  /// A scan stamped `stamp_ns` (pad clock) arrived at host time `now_ns`.
  void push(std::int64_t stamp_ns, std::int64_t now_ns, Scan scan) {
    held_.push_back({stamp_ns, now_ns, std::move(scan)});
  }

  /// Hands to `take(Scan&&)`, oldest first, every held scan CCT may have now: stamped at or
  /// before `taken_until_ns` (the end of the newest slice CCT has taken or is about to take;
  /// nullopt before the first), all of them when `events_stalled`, and those held for
  /// `max_hold_ns` by host time `now_ns`. Scans keep their arrival order (the radar driver
  /// publishes in stamp order; CCT counts one out of order).
  template <class Take>
  void release(std::optional<std::int64_t> taken_until_ns, bool events_stalled,
               std::int64_t now_ns, Take&& take) {
    while (!held_.empty()) {
      Held& h = held_.front();
      const bool events_past = taken_until_ns && h.stamp_ns <= *taken_until_ns;
      const bool waited = now_ns - h.arrival_ns >= max_hold_ns_;
      if (!events_past && !events_stalled && !waited) break;
      if (!events_past && !events_stalled) ++released_by_timeout_;
      Scan s = std::move(h.scan);
      held_.pop_front();
      take(std::move(s));
    }
  }

  std::size_t held() const { return held_.size(); }
  /// Scans released because they had waited max_hold_ns while the events kept coming, behind.
  std::uint64_t released_by_timeout() const { return released_by_timeout_; }

 private:
  struct Held {
    std::int64_t stamp_ns;
    std::int64_t arrival_ns;
    Scan scan;
  };
  std::int64_t max_hold_ns_;
  std::deque<Held> held_;
  std::uint64_t released_by_timeout_ = 0;
};

}  // namespace mmeloc::tracker
