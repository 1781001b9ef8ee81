#pragma once
// DroneMeasurement / ImuSample (IDL) to the GAJO core's Measurement / ImuSample, and the core's
// Location to DroneLocation (IDL): the only place the two meet.

#include <cstdint>
#include <string>

#include "mmeloc/msg/DroneLocation.h"
#include "mmeloc/msg/DroneMeasurement.h"
#include "mmeloc/msg/ImuSample.h"
#include "mmeloc/optimizer/types.hpp"

namespace mmeloc::optimizer {

/// DroneMeasurement.flags bit the tracker adds beyond the IDL's constants
/// (mmeloc::tracker::flags::kTranslationValid): radar_translation_E holds U_E (eq. 5).
inline constexpr std::uint32_t kMeasurementTranslationValid = 16;

/// Converts `in` into `out`. Returns an empty string when the measurement is usable, otherwise
/// why it is not (a NaN or an absurd value in a field its flags declare valid, or a bad stamp);
/// `out` is then unspecified and the measurement must be skipped.
std::string from_msg(const msg::DroneMeasurement& in, Measurement& out);

/// Converts `in` into `out`; false (and a reason in `why`) when a value is NaN or absurd.
bool from_msg(const msg::ImuSample& in, ImuSample& out, std::string& why);

/// Fills `out` from `location`: header stage stamps copied from the triggering measurement's
/// header `input` (t_optimizer_* left for the caller), pad id, frame "W", stamp, seq.
void to_msg(const Location& location, const msg::Header& input, const std::string& pad_id,
            std::uint64_t seq, msg::DroneLocation& out);

msg::LocationStatus to_msg(Status status);

}  // namespace mmeloc::optimizer
