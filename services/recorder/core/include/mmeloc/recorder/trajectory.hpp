#pragma once
// Trajectory files for evaluation tools: TUM (one pose per line, "timestamp tx ty tz qx qy qz qw",
// seconds and metres, quaternion x y z w) and plain CSV, plus the absolute position error of an
// estimate against a reference trajectory.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

namespace mmeloc::recorder {

struct PoseStamped {
  std::int64_t stamp_ns = 0;             ///< [ns] time the pose refers to
  double p[3] = {0, 0, 0};               ///< [m] position
  double q_xyzw[4] = {0, 0, 0, 1};       ///< orientation (x, y, z, w); identity when unknown
};

/// Writes TUM lines; the timestamp is printed exactly (seconds with nine decimals, from integer
/// nanoseconds), positions and quaternions with nine decimals. Throws std::runtime_error when the
/// stream fails.
void write_tum(std::ostream& out, const std::vector<PoseStamped>& poses);
/// Reads TUM lines ('#' comments and blank lines skipped). Throws std::runtime_error naming the
/// line for a malformed one.
std::vector<PoseStamped> read_tum(std::istream& in);

struct PositionError {
  std::size_t matched = 0;  ///< estimate poses with a reference pose within the tolerance
  double rmse_m = 0;        ///< [m] root mean square position error over the matched poses
  double max_m = 0;         ///< [m] largest position error
};

/// Absolute position error, without alignment (both trajectories are in the pad frame W): every
/// estimate pose is paired with the reference pose nearest in time, if within `max_dt_ns`.
PositionError position_error(const std::vector<PoseStamped>& estimate,
                             const std::vector<PoseStamped>& reference, std::int64_t max_dt_ns);

/// RFC 4180 CSV: a header line, then one line per row; fields with a comma, quote or line break
/// are quoted.
void write_csv(std::ostream& out, const std::vector<std::string>& columns,
               const std::vector<std::vector<std::string>>& rows);
void write_csv_row(std::ostream& out, const std::vector<std::string>& fields);

}  // namespace mmeloc::recorder
