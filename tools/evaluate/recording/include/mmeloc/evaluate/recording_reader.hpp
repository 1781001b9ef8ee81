#pragma once
/// @file
/// Reads one pad's outputs, ground truth and health reports out of a recording (mmeloc-recorder:
/// one file or a split set) into a RecordedRun, decoding the recorded CDR samples.

#include <filesystem>
#include <string>
#include <vector>

#include "mmeloc/evaluate/recorded_run.hpp"

namespace mmeloc::evaluate {

/// Pads that published DroneLocation in the recording.
std::vector<std::string> recorded_pads(const std::filesystem::path& recording);

/// One pad's share. `pad` empty: the recording's only pad with DroneLocation. Throws
/// std::runtime_error naming the recording when it cannot be read, has no DroneLocation or no
/// GroundTruth for the pad, or when `pad` is empty and several pads are recorded (listing them).
RecordedRun read_recorded_run(const std::filesystem::path& recording, const std::string& pad = "");

}  // namespace mmeloc::evaluate
