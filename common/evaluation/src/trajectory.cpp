#include "mmeloc/evaluation/trajectory.hpp"

#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace mmeloc::evaluation {

void write_tum(std::ostream& out, const Trajectory& t) {
  out << "# timestamp tx ty tz qx qy qz qw (s, m; orientation not estimated: identity)\n";
  for (const auto& s : t) {
    // Seconds with all nine nanosecond digits, written from the integer so no rounding occurs.
    const std::int64_t sec = s.stamp_ns >= 0 ? s.stamp_ns / 1'000'000'000
                                             : -((-s.stamp_ns + 999'999'999) / 1'000'000'000);
    const std::int64_t frac = s.stamp_ns - sec * 1'000'000'000;
    out << sec << '.' << std::setw(9) << std::setfill('0') << frac << std::setfill(' ')
        << std::fixed << std::setprecision(6) << ' ' << s.p.x() << ' ' << s.p.y() << ' '
        << s.p.z() << " 0 0 0 1\n";
    out.unsetf(std::ios::floatfield);
  }
}

Trajectory read_tum(std::istream& in, const std::string& name) {
  Trajectory t;
  std::string line;
  int line_no = 0;
  auto fail = [&](const std::string& why) {
    throw std::runtime_error(name + ":" + std::to_string(line_no) + ": " + why);
  };
  while (std::getline(in, line)) {
    ++line_no;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream ss(line);
    double v[8];
    for (int k = 0; k < 8; ++k) {
      if (!(ss >> v[k]) || !std::isfinite(v[k])) {
        fail("expected 8 numbers 'timestamp tx ty tz qx qy qz qw', got '" + line + "'");
      }
    }
    std::string rest;
    if (ss >> rest) fail("more than 8 values in '" + line + "'");
    const double qn = std::sqrt(v[4] * v[4] + v[5] * v[5] + v[6] * v[6] + v[7] * v[7]);
    if (std::abs(qn - 1.0) > 1e-3) fail("quaternion is not unit length (|q| = " + std::to_string(qn) + ")");
    TimedPosition s;
    s.stamp_ns = static_cast<std::int64_t>(std::llround(v[0] * 1e9));
    s.p = {v[1], v[2], v[3]};
    if (!t.empty() && s.stamp_ns <= t.back().stamp_ns) fail("timestamp not increasing");
    t.push_back(s);
  }
  return t;
}

Trajectory read_tum(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file + ": cannot open");
  return read_tum(in, file);
}

}  // namespace mmeloc::evaluation
