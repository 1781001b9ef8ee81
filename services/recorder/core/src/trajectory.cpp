#include "mmeloc/recorder/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <istream>
#include <ostream>
#include <sstream>
#include <stdexcept>

namespace mmeloc::recorder {

namespace {

std::string seconds_exact(std::int64_t ns) {
  const bool negative = ns < 0;
  const std::uint64_t a = negative ? static_cast<std::uint64_t>(-(ns + 1)) + 1
                                   : static_cast<std::uint64_t>(ns);
  char buf[48];
  std::snprintf(buf, sizeof buf, "%s%llu.%09llu", negative ? "-" : "",
                static_cast<unsigned long long>(a / 1'000'000'000ULL),
                static_cast<unsigned long long>(a % 1'000'000'000ULL));
  return buf;
}

}  // namespace

void write_tum(std::ostream& out, const std::vector<PoseStamped>& poses) {
  char buf[256];
  for (const auto& p : poses) {
    std::snprintf(buf, sizeof buf, " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.p[0], p.p[1], p.p[2],
                  p.q_xyzw[0], p.q_xyzw[1], p.q_xyzw[2], p.q_xyzw[3]);
    out << seconds_exact(p.stamp_ns) << buf;
  }
  if (!out) throw std::runtime_error("cannot write the TUM file");
}

std::vector<PoseStamped> read_tum(std::istream& in) {
  std::vector<PoseStamped> poses;
  std::string line;
  int number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream s(line);
    double t = 0;
    PoseStamped p;
    if (!(s >> t >> p.p[0] >> p.p[1] >> p.p[2] >> p.q_xyzw[0] >> p.q_xyzw[1] >> p.q_xyzw[2] >>
          p.q_xyzw[3])) {
      throw std::runtime_error("TUM line " + std::to_string(number) +
                               ": expected 'timestamp tx ty tz qx qy qz qw'");
    }
    p.stamp_ns = std::llround(t * 1e9);
    poses.push_back(p);
  }
  return poses;
}

PositionError position_error(const std::vector<PoseStamped>& estimate,
                             const std::vector<PoseStamped>& reference, std::int64_t max_dt_ns) {
  std::vector<PoseStamped> ref = reference;
  std::sort(ref.begin(), ref.end(),
            [](const PoseStamped& a, const PoseStamped& b) { return a.stamp_ns < b.stamp_ns; });
  PositionError e;
  double sum_sq = 0;
  for (const auto& est : estimate) {
    auto it = std::lower_bound(
        ref.begin(), ref.end(), est.stamp_ns,
        [](const PoseStamped& r, std::int64_t t) { return r.stamp_ns < t; });
    const PoseStamped* best = nullptr;
    std::int64_t best_dt = 0;
    for (auto c : {it, it == ref.begin() ? ref.end() : std::prev(it)}) {
      if (c == ref.end()) continue;
      const std::int64_t dt = std::llabs(c->stamp_ns - est.stamp_ns);
      if (best == nullptr || dt < best_dt) {
        best = &*c;
        best_dt = dt;
      }
    }
    if (best == nullptr || best_dt > max_dt_ns) continue;
    const double dx = est.p[0] - best->p[0], dy = est.p[1] - best->p[1], dz = est.p[2] - best->p[2];
    const double d2 = dx * dx + dy * dy + dz * dz;
    sum_sq += d2;
    e.max_m = std::max(e.max_m, std::sqrt(d2));
    ++e.matched;
  }
  if (e.matched > 0) e.rmse_m = std::sqrt(sum_sq / static_cast<double>(e.matched));
  return e;
}

void write_csv_row(std::ostream& out, const std::vector<std::string>& fields) {
  for (std::size_t i = 0; i < fields.size(); ++i) {
    if (i > 0) out << ',';
    const std::string& f = fields[i];
    if (f.find_first_of(",\"\r\n") == std::string::npos) {
      out << f;
    } else {
      out << '"';
      for (char c : f) {
        if (c == '"') out << '"';
        out << c;
      }
      out << '"';
    }
  }
  out << '\n';
}

void write_csv(std::ostream& out, const std::vector<std::string>& columns,
               const std::vector<std::vector<std::string>>& rows) {
  write_csv_row(out, columns);
  for (const auto& r : rows) write_csv_row(out, r);
  if (!out) throw std::runtime_error("cannot write the CSV file");
}

}  // namespace mmeloc::recorder
