#pragma once
// Cuts a time-ordered event stream into fixed slices [k T, (k+1) T) of sensor time, as the
// EventPacket topic carries them. DDS-free: the event-driver node feeds it from a file decoder and
// publishes each completed slice, and mmeloc-evaluate slices event files with it the same way. A
// slice with no events is still emitted (the tracker's clock advances and a silent camera is
// visible as empty packets).

#include "mmeloc/event_driver/event.hpp"

#include <cstdint>
#include <functional>
#include <span>
#include <vector>

namespace mmeloc::event_driver {

class EventSlicer {
 public:
  /// `on_slice(begin_us, end_us, events)` is called once per slice, in time order.
  using SliceCallback =
      std::function<void(std::int64_t begin_us, std::int64_t end_us, std::span<const Event>)>;

  EventSlicer(std::int64_t slice_us, SliceCallback on_slice)
      : slice_us_(slice_us), on_slice_(std::move(on_slice)) {}

  /// EventSink: events in non-decreasing time (an event earlier than the open slice is put into
  /// it and counted as late rather than reordering what was already published).
  void on_events(std::span<const Event> batch) {
    for (const Event& e : batch) {
      if (!started_) {
        started_ = true;
        begin_us_ = floor_div(e.t_us, slice_us_) * slice_us_;
      }
      while (e.t_us >= begin_us_ + slice_us_) emit();
      if (e.t_us < begin_us_) ++late_events_;
      pending_.push_back(e);
    }
  }
  void on_trigger(const TriggerEvent&) { ++triggers_; }

  /// Emits the open slice (end of stream).
  void flush() {
    if (started_ && !pending_.empty()) emit();
  }

  std::uint64_t late_events() const { return late_events_; }
  std::uint64_t triggers() const { return triggers_; }
  std::uint64_t slices() const { return slices_; }

 private:
  static std::int64_t floor_div(std::int64_t a, std::int64_t b) {
    return a >= 0 ? a / b : -((-a + b - 1) / b);
  }
  void emit() {
    on_slice_(begin_us_, begin_us_ + slice_us_, pending_);
    pending_.clear();
    begin_us_ += slice_us_;
    ++slices_;
  }

  std::int64_t slice_us_;
  SliceCallback on_slice_;
  bool started_ = false;
  std::int64_t begin_us_ = 0;
  std::vector<Event> pending_;
  std::uint64_t late_events_ = 0, triggers_ = 0, slices_ = 0;
};

}  // namespace mmeloc::event_driver
