#include "mmeloc/event_driver/event_stats.hpp"

#include <algorithm>

namespace mmeloc::event_driver {

std::string Sum128::str() const {
  if (hi == 0) return std::to_string(lo);
  // Long division by 10 on two 64-bit halves, via 32-bit limbs.
  std::uint32_t limbs[4] = {static_cast<std::uint32_t>(hi >> 32), static_cast<std::uint32_t>(hi),
                            static_cast<std::uint32_t>(lo >> 32), static_cast<std::uint32_t>(lo)};
  std::string digits;
  auto nonzero = [&] { return limbs[0] | limbs[1] | limbs[2] | limbs[3]; };
  while (nonzero() != 0) {
    std::uint64_t rem = 0;
    for (auto& limb : limbs) {
      const std::uint64_t cur = (rem << 32) | limb;
      limb = static_cast<std::uint32_t>(cur / 10);
      rem = cur % 10;
    }
    digits.push_back(static_cast<char>('0' + rem));
  }
  std::reverse(digits.begin(), digits.end());
  return digits;
}

void StatsSink::on_events(std::span<const Event> batch) {
  if (batch.empty()) return;
  if (events == 0) t_first_us = batch.front().t_us;
  std::int64_t prev = events == 0 ? batch.front().t_us : t_last_us;
  std::uint64_t sx = 0;
  std::uint64_t sy = 0;
  std::uint64_t sp = 0;
  for (const Event& e : batch) {
    sum_t.add(static_cast<std::uint64_t>(e.t_us));
    sx += e.x;
    sy += e.y;
    sp += e.p;
    x_max = std::max<std::uint32_t>(x_max, e.x);
    y_max = std::max<std::uint32_t>(y_max, e.y);
    t_min_us = std::min(t_min_us, e.t_us);
    t_max_us = std::max(t_max_us, e.t_us);
    out_of_order += e.t_us < prev ? 1 : 0;
    prev = e.t_us;
  }
  sum_x += sx;
  sum_y += sy;
  sum_p += sp;
  on += sp;
  events += batch.size();
  t_last_us = batch.back().t_us;
}

void StatsSink::on_trigger(const TriggerEvent& trigger) {
  ++triggers;
  triggers_rising += trigger.value;
  trigger_sum_t.add(static_cast<std::uint64_t>(trigger.t_us));
  trigger_sum_id += trigger.id;
}

}  // namespace mmeloc::event_driver
