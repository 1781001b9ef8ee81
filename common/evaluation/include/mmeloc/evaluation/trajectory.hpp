#pragma once
/// @file
/// Timed 3D positions (an estimated or a ground-truth trajectory) and the TUM trajectory format
/// (`timestamp tx ty tz qx qy qz qw`, seconds and metres, one pose per line, `#` comments), which
/// standard trajectory-evaluation tools read.

#include <Eigen/Core>
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace mmeloc::evaluation {

struct TimedPosition {
  std::int64_t stamp_ns = 0;  ///< [ns] time the position refers to (the output's own stamp)
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  ///< [m]
};

/// Positions in increasing stamp order (a trajectory).
using Trajectory = std::vector<TimedPosition>;

/// Writes `t` as TUM lines with the identity orientation (the system estimates position only).
/// Stamps are printed in seconds with nanosecond digits, positions to 1 um.
void write_tum(std::ostream& out, const Trajectory& t);

/// Reads a TUM file. Throws std::runtime_error naming the file and line on a line that is not
/// eight numbers, a quaternion that is not unit length (1e-3), or a stamp not increasing.
Trajectory read_tum(const std::string& file);

/// Same, from a stream; `name` is used in error messages.
Trajectory read_tum(std::istream& in, const std::string& name);

}  // namespace mmeloc::evaluation
