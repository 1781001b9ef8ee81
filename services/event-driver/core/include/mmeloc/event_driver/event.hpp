/// @file
/// Domain types of the event-driver core: change-detection events, trigger events, sensor geometry
/// and the sink concept through which every decoder hands out what it decoded.
#pragma once

#include <concepts>
#include <cstdint>
#include <span>
#include <vector>

namespace mmeloc::event_driver {

/// One change-detection (CD) event.
struct Event {
  std::int64_t t_us;  ///< [us] sensor clock; 24-bit (EVT 3.0) / 34-bit (EVT 2.0) wraps are unrolled
  std::uint16_t x;    ///< [px] column of the pixel array, 0 .. width-1
  std::uint16_t y;    ///< [px] row of the pixel array, 0 .. height-1
  std::uint8_t p;     ///< polarity: 1 = ON (log intensity rose), 0 = OFF
  friend bool operator==(const Event&, const Event&) = default;
};

/// One external-trigger edge as time-stamped by the sensor.
struct TriggerEvent {
  std::int64_t t_us;   ///< [us] same clock as Event::t_us
  std::uint8_t id;     ///< trigger channel
  std::uint8_t value;  ///< 1 = rising edge, 0 = falling edge
  friend bool operator==(const TriggerEvent&, const TriggerEvent&) = default;
};

/// Size of the pixel array. A zero width or height means "not known": no bounds are then enforced.
struct Geometry {
  std::uint32_t width = 0;   ///< [px]
  std::uint32_t height = 0;  ///< [px]
  [[nodiscard]] constexpr bool known() const { return width > 0 && height > 0; }
  friend bool operator==(const Geometry&, const Geometry&) = default;
};

/// What a decoder pushes its output into. Events arrive in batches (one call per batch, never per
/// event, so the sink's cost is amortised); a trigger is delivered only after every event decoded
/// before it has been delivered, so stream order is kept across the two calls. The span is only
/// valid during the call.
template <class S>
concept EventSink = requires(S& sink, std::span<const Event> events, const TriggerEvent& trigger) {
  sink.on_events(events);
  sink.on_trigger(trigger);
};

/// Sink that appends everything to vectors; for tests, tools and small files (memory grows with
/// the input, unlike the decoders themselves).
struct VectorSink {
  std::vector<Event> events;
  std::vector<TriggerEvent> triggers;
  void on_events(std::span<const Event> batch) {
    events.insert(events.end(), batch.begin(), batch.end());
  }
  void on_trigger(const TriggerEvent& trigger) { triggers.push_back(trigger); }
};

/// Sink that drops everything (for benchmarks and counting-only passes).
struct NullSink {
  void on_events(std::span<const Event>) {}
  void on_trigger(const TriggerEvent&) {}
};

}  // namespace mmeloc::event_driver
