/// @file
/// Ground-truth labels of simulated events. A label says what made the pixel fire; labels travel
/// in a parallel array beside the event stream (index i labels event i), never inside Event, so
/// the stream is exactly what a real camera would deliver.
#pragma once

#include <cstdint>
#include <string_view>

namespace mmeloc::event_driver::sim {

/// What caused an event.
enum class EventSource : std::uint8_t {
  kNoise = 0,       ///< background activity (Poisson, both polarities)
  kHotPixel = 1,    ///< one of the few pixels firing at a high rate
  kDroneBody = 2,   ///< the target drone's fuselage, arms or motors moving
  kPropeller = 3,   ///< a blade of the target drone's rotor `rotor`
  kDistractor = 4,  ///< ball, bird, blinking light or shadow `id`
  kOtherDrone = 5,  ///< another drone `id` (body, or rotor `rotor` if it was a blade)
  kRain = 6,        ///< a raindrop falling through the view (the scene's rain)
};
inline constexpr int kEventSourceCount = 7;

/// "noise", "hot_pixel", "drone_body", "propeller", "distractor", "other_drone", "rain".
std::string_view to_string(EventSource source);

inline constexpr std::uint8_t kNoRotor = 0xFF;

/// Label of one event.
struct EventLabel {
  EventSource source = EventSource::kNoise;
  std::uint8_t rotor = kNoRotor;  ///< rotor index for blade events, else kNoRotor
  std::int32_t id = -1;           ///< 0 target drone, distractor id (scenario numbering), -1 noise
  friend bool operator==(const EventLabel&, const EventLabel&) = default;
};

/// Target drone, body or propeller.
constexpr bool is_target_drone(const EventLabel& l) {
  return l.source == EventSource::kDroneBody || l.source == EventSource::kPropeller;
}
/// Background activity or hot pixel.
constexpr bool is_noise(const EventLabel& l) {
  return l.source == EventSource::kNoise || l.source == EventSource::kHotPixel;
}

/// Compact form used inside the simulator: source (4 bits) | rotor (8 bits) | id + 1 (20 bits).
constexpr std::uint32_t pack_label(EventSource source, std::uint8_t rotor, std::int32_t id) {
  return (static_cast<std::uint32_t>(source) << 28) | (static_cast<std::uint32_t>(rotor) << 20) |
         (static_cast<std::uint32_t>(id + 1) & 0xFFFFFu);
}
constexpr EventLabel unpack_label(std::uint32_t packed) {
  return {static_cast<EventSource>(packed >> 28), static_cast<std::uint8_t>((packed >> 20) & 0xFF),
          static_cast<std::int32_t>(packed & 0xFFFFFu) - 1};
}

}  // namespace mmeloc::event_driver::sim
