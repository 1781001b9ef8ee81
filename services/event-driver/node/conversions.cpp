#include "conversions.hpp"

#include "mmeloc/msg/event_packing.hpp"

namespace mmeloc::event_driver {

void to_msg(std::int64_t begin_us, std::int64_t end_us, std::span<const Event> events,
            Geometry geometry, const PacketCounters& counters, const std::string& pad_id,
            std::uint64_t seq, msg::EventPacket& packet) {
  const std::int64_t begin_ns = begin_us * 1000;
  packet.header().pad_id(pad_id);
  packet.header().frame_id("E");
  packet.header().stamp_ns(end_us * 1000);
  packet.header().seq(seq);
  packet.width(static_cast<std::uint16_t>(geometry.width));
  packet.height(static_cast<std::uint16_t>(geometry.height));
  packet.slice_begin_ns(begin_ns);
  packet.slice_end_ns(end_us * 1000);
  packet.decode_errors_total(counters.decode_errors_total);
  packet.out_of_range_total(counters.out_of_range_total);
  packet.overflow_events_total(counters.overflow_events_total);
  packet.overflow_slices_total(counters.overflow_slices_total);
  auto& words = packet.events();
  words.resize(events.size());
  for (std::size_t i = 0; i < events.size(); ++i) {
    const Event& e = events[i];
    // An event stamped before its slice (late) is put at the slice's start.
    const std::int64_t dt_ns = e.t_us * 1000 >= begin_ns ? e.t_us * 1000 - begin_ns : 0;
    words[i] = msg::pack_event(e.x, e.y, e.p != 0, static_cast<std::uint64_t>(dt_ns));
  }
  packet.event_count(static_cast<std::uint32_t>(events.size()));
}

}  // namespace mmeloc::event_driver
