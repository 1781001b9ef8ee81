#pragma once
/// @file
/// A FIFO of the kept events of a sliding time window. The window stages (grid detection,
/// micro-motion histogram) push every kept event and pop the expired ones at each slice end, so
/// their per-cell counts are exact sliding-window counts at a constant cost per event.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace mmeloc::tracker {

/// One kept event as the window stages store it: 8 bytes, so that the rings' memory traffic stays
/// small at tens of millions of events per second. The time is kept modulo 2^32 us; windows are
/// at most a second, so differences between an entry and "now" never wrap (the stages clear
/// themselves after a gap of 2^30 us without events).
struct WindowEvent {
  std::uint32_t t_low = 0;   ///< [us] pad clock, modulo 2^32
  std::uint16_t x = 0;       ///< [px]
  std::uint16_t y : 15 = 0;  ///< [px]
  std::uint16_t p : 1 = 0;   ///< 1 = ON

  static WindowEvent make(std::int64_t t_us, int x, int y, int p) {
    WindowEvent e;
    e.t_low = static_cast<std::uint32_t>(t_us);
    e.x = static_cast<std::uint16_t>(x);
    e.y = static_cast<std::uint16_t>(y) & 0x7FFFu;
    e.p = static_cast<std::uint16_t>(p) & 1u;
    return e;
  }
  /// True when this event's time is at or before `t_us` (both within 2^31 us of each other).
  [[nodiscard]] bool at_or_before(std::int64_t t_us) const {
    return static_cast<std::int32_t>(t_low - static_cast<std::uint32_t>(t_us)) <= 0;
  }
};
static_assert(sizeof(WindowEvent) == 8);

/// Ring buffer with power-of-two capacity that doubles when full. Memory grows to the largest
/// window ever held and is then reused: no allocation per event in steady state.
class EventRing {
 public:
  explicit EventRing(std::size_t initial_capacity = 1u << 16) {
    std::size_t c = 1;
    while (c < initial_capacity) c <<= 1;
    buf_.resize(c);
    mask_ = c - 1;
  }

  [[gnu::always_inline]] void push(const WindowEvent& e) {
    if (size_ == buf_.size()) grow();
    buf_[(head_ + size_) & mask_] = e;
    ++size_;
  }
  [[nodiscard]] const WindowEvent& front() const { return buf_[head_]; }
  void pop_front() {
    head_ = (head_ + 1) & mask_;
    --size_;
  }
  /// i-th oldest event, 0 <= i < size().
  [[nodiscard]] const WindowEvent& operator[](std::size_t i) const {
    return buf_[(head_ + i) & mask_];
  }
  [[nodiscard]] std::size_t size() const { return size_; }
  [[nodiscard]] bool empty() const { return size_ == 0; }
  void clear() {
    head_ = 0;
    size_ = 0;
  }

  /// Calls f(e) for every event, oldest first, without the modulo per element.
  template <class F>
  void for_each(F&& f) const {
    const std::size_t first = std::min(size_, buf_.size() - head_);
    for (std::size_t i = 0; i < first; ++i) f(buf_[head_ + i]);
    for (std::size_t i = 0; i < size_ - first; ++i) f(buf_[i]);
  }

 private:
  [[gnu::noinline]] void grow() {
    std::vector<WindowEvent> bigger(buf_.size() * 2);
    for (std::size_t i = 0; i < size_; ++i) bigger[i] = (*this)[i];
    buf_.swap(bigger);
    head_ = 0;
    mask_ = buf_.size() - 1;
  }
  std::vector<WindowEvent> buf_;
  std::size_t mask_ = 0;
  std::size_t head_ = 0;
  std::size_t size_ = 0;
};

}  // namespace mmeloc::tracker
