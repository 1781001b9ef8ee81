#pragma once
// IDL <-> tracker core types: the only place they meet.

#include "mmeloc/event_driver/event.hpp"
#include "mmeloc/msg/DroneMeasurement.h"
#include "mmeloc/msg/EventPacket.h"
#include "mmeloc/msg/ObjectTrack.h"
#include "mmeloc/msg/RadarScan.h"
#include "mmeloc/radar_driver/radar_frame.hpp"
#include "mmeloc/tracker/types.hpp"

#include <vector>

namespace mmeloc::tracker {

/// Unpacks an EventPacket into events (t in us of the pad clock); `events` is reused.
void from_msg(const msg::EventPacket& packet, std::vector<event_driver::Event>& events);
void from_msg(const msg::RadarScan& scan, std::vector<radar_driver::RadarPoint>& points);
void to_msg(const DroneMeasurement& m, msg::DroneMeasurement& out);
void to_msg(const std::vector<ObjectTrack>& tracks, msg::ObjectTrackArray& out);

}  // namespace mmeloc::tracker
