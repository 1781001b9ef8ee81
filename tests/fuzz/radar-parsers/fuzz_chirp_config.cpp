// libFuzzer target: the .cfg parser on arbitrary text. A configuration it accepts must give
// finite, positive chirp figures; every error must name a line of the text (or 0).
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "mmeloc/radar_driver/chirp_config.hpp"

using namespace mmeloc::radar_driver;

namespace {
void check(bool ok) {
  if (!ok) std::abort();
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  int lines = 1;
  for (char c : text) lines += c == '\n';
  const ChirpConfigParse p = parse_chirp_config(text);
  for (const CfgError& e : p.errors) check(e.line >= 0 && e.line <= lines && !e.message.empty());
  check(p.ok() == p.errors.empty());
  if (p.ok()) {
    const ChirpConfig& c = *p.config;
    for (double v : {c.bandwidth_hz(), c.range_resolution_m(), c.max_range_m(), c.wavelength_m(),
                     c.max_velocity_mps(), c.doppler_resolution_mps(), c.frame_rate_hz()}) {
      check(std::isfinite(v) && v > 0);
    }
    check(c.active_frame_time_s() <= c.frame_period_s * (1 + 1e-9));
    check(c.num_virtual_antennas() >= 1 && !c.tx_order.empty());
  }
  for (const CfgCommandLine& l : cfg_command_lines(text)) {
    check(l.line >= 1 && l.line <= lines && !l.text.empty() && l.text.front() != '%');
  }
  return 0;
}
