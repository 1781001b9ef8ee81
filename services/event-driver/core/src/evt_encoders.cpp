#include "mmeloc/event_driver/evt_encoders.hpp"

#include <algorithm>
#include <stdexcept>

#include "mmeloc/event_driver/evt2_decoder.hpp"
#include "mmeloc/event_driver/evt3_decoder.hpp"
#include "mmeloc/event_driver/raw_header.hpp"

namespace mmeloc::event_driver {
namespace {

void check_geometry(Geometry g, const char* who) {
  if (!g.known() || g.width > 2048 || g.height > 2048) {
    throw std::invalid_argument(std::string(who) + ": geometry must be within 1..2048 x 1..2048");
  }
}

void check_event(const Event& e, Geometry g) {
  if (e.x >= g.width || e.y >= g.height) {
    throw std::invalid_argument("event encoder: event (" + std::to_string(e.x) + "," +
                                std::to_string(e.y) + ") outside the geometry");
  }
  if (e.p > 1) throw std::invalid_argument("event encoder: polarity must be 0 or 1");
}

}  // namespace

// ---------------------------------------------------------------- EVT 3.0

Evt3Encoder::Evt3Encoder(Geometry geometry) : geometry_(geometry) {
  check_geometry(geometry, "Evt3Encoder");
}

void Evt3Encoder::put(std::uint16_t word, std::vector<std::uint8_t>& out) {
  out.push_back(static_cast<std::uint8_t>(word & 0xFF));
  out.push_back(static_cast<std::uint8_t>(word >> 8));
}

void Evt3Encoder::check_time(std::int64_t t_us) {
  if (t_us < 0) throw std::invalid_argument("Evt3Encoder: negative time");
  if (t_us < last_t_us_) throw std::invalid_argument("Evt3Encoder: time goes backwards");
  last_t_us_ = t_us;
}

void Evt3Encoder::advance_time(std::int64_t t_us, std::vector<std::uint8_t>& out) {
  const std::int64_t target = t_us >> 12;
  auto time_high = [&](std::int64_t th) {
    put(static_cast<std::uint16_t>((evt3::kTimeHigh << 12) | (th & 0xFFF)), out);
    time_high_ = th;
    time_low_ = -1;
  };
  if (time_high_ < 0) time_high(0);
  while (time_high_ < target) {
    const std::int64_t loop = time_high_ >> 12;
    if ((target >> 12) == loop) {
      time_high(target);  // forward within one 24-bit period: any jump decodes unambiguously
    } else if ((time_high_ & 0xFFF) != 0xFFF) {
      time_high((loop << 12) | 0xFFF);  // last step before the wrap ...
    } else {
      time_high(time_high_ + 1);  // ... then 4095 -> 0, which the decoder takes for a wrap
    }
  }
  const auto low = static_cast<std::int32_t>(t_us & 0xFFF);
  if (time_low_ != low) {
    put(static_cast<std::uint16_t>((evt3::kTimeLow << 12) | low), out);
    time_low_ = low;
  }
}

void Evt3Encoder::encode_run(std::span<const Event> run, std::vector<std::uint8_t>& out) {
  const Event& first = run.front();
  advance_time(first.t_us, out);
  if (y_ != first.y) {
    put(static_cast<std::uint16_t>((evt3::kAddrY << 12) | first.y), out);
    y_ = first.y;
  }
  const auto pol = static_cast<std::uint16_t>(first.p << 11);
  if (run.size() == 1) {
    put(static_cast<std::uint16_t>((evt3::kAddrX << 12) | pol | first.x), out);
    return;
  }
  std::int32_t base = first.x;
  put(static_cast<std::uint16_t>((evt3::kVectBaseX << 12) | pol | first.x), out);
  std::size_t i = 0;
  while (i < run.size()) {
    if (run[i].x >= base + 12) {  // a gap: restart the vector rather than send empty masks
      base = run[i].x;
      put(static_cast<std::uint16_t>((evt3::kVectBaseX << 12) | pol | run[i].x), out);
    }
    std::uint32_t mask = 0;
    while (i < run.size() && run[i].x < base + 12) {
      mask |= 1U << (run[i].x - base);
      ++i;
    }
    if ((mask & 0xF00U) == 0) {
      put(static_cast<std::uint16_t>((evt3::kVect8 << 12) | mask), out);
      base += 8;
    } else {
      put(static_cast<std::uint16_t>((evt3::kVect12 << 12) | mask), out);
      base += 12;
    }
  }
}

void Evt3Encoder::encode(std::span<const Event> events, std::span<const TriggerEvent> triggers,
                         std::vector<std::uint8_t>& out) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < events.size() || j < triggers.size()) {
    if (j < triggers.size() && (i == events.size() || triggers[j].t_us <= events[i].t_us)) {
      const TriggerEvent& tr = triggers[j++];
      if (tr.id > 15 || tr.value > 1) {
        throw std::invalid_argument("Evt3Encoder: trigger id must be <= 15 and value 0/1");
      }
      check_time(tr.t_us);
      advance_time(tr.t_us, out);
      put(static_cast<std::uint16_t>((evt3::kExtTrigger << 12) | (tr.id << 8) | tr.value), out);
      continue;
    }
    const Event& e = events[i];
    check_event(e, geometry_);
    check_time(e.t_us);
    std::size_t r = i + 1;
    while (r < events.size() && events[r].t_us == e.t_us && events[r].y == e.y &&
           events[r].p == e.p && events[r].x > events[r - 1].x &&
           (j == triggers.size() || triggers[j].t_us > e.t_us)) {
      check_event(events[r], geometry_);
      ++r;
    }
    encode_run(events.subspan(i, r - i), out);
    i = r;
  }
}

// ---------------------------------------------------------------- EVT 2.0

Evt2Encoder::Evt2Encoder(Geometry geometry) : geometry_(geometry) {
  check_geometry(geometry, "Evt2Encoder");
}

void Evt2Encoder::put(std::uint32_t word, std::vector<std::uint8_t>& out) {
  for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(word >> (8 * b)));
}

void Evt2Encoder::check_time(std::int64_t t_us) {
  if (t_us < 0) throw std::invalid_argument("Evt2Encoder: negative time");
  if (t_us < last_t_us_) throw std::invalid_argument("Evt2Encoder: time goes backwards");
  last_t_us_ = t_us;
}

void Evt2Encoder::advance_time(std::int64_t t_us, std::vector<std::uint8_t>& out) {
  constexpr std::int64_t kMask = 0x0FFFFFFF;
  const std::int64_t target = t_us >> 6;
  auto time_high = [&](std::int64_t th) {
    put((evt2::kTimeHigh << 28) | static_cast<std::uint32_t>(th & kMask), out);
    time_high_ = th;
  };
  if (time_high_ < 0) time_high(std::min<std::int64_t>(target, kMask));
  while (time_high_ < target) {
    const std::int64_t loop = time_high_ >> 28;
    if ((target >> 28) == loop) {
      time_high(target);
    } else if ((time_high_ & kMask) != kMask) {
      time_high((loop << 28) | kMask);
    } else {
      time_high(time_high_ + 1);
    }
  }
}

void Evt2Encoder::encode(std::span<const Event> events, std::span<const TriggerEvent> triggers,
                         std::vector<std::uint8_t>& out) {
  std::size_t i = 0;
  std::size_t j = 0;
  while (i < events.size() || j < triggers.size()) {
    if (j < triggers.size() && (i == events.size() || triggers[j].t_us <= events[i].t_us)) {
      const TriggerEvent& tr = triggers[j++];
      if (tr.id > 31 || tr.value > 1) {
        throw std::invalid_argument("Evt2Encoder: trigger id must be <= 31 and value 0/1");
      }
      check_time(tr.t_us);
      advance_time(tr.t_us, out);
      put((evt2::kExtTrigger << 28) | (static_cast<std::uint32_t>(tr.t_us & 0x3F) << 22) |
              (static_cast<std::uint32_t>(tr.id) << 8) | tr.value,
          out);
      continue;
    }
    const Event& e = events[i++];
    check_event(e, geometry_);
    check_time(e.t_us);
    advance_time(e.t_us, out);
    put((static_cast<std::uint32_t>(e.p) << 28) |
            (static_cast<std::uint32_t>(e.t_us & 0x3F) << 22) |
            (static_cast<std::uint32_t>(e.x) << 11) | e.y,
        out);
  }
}

// ---------------------------------------------------------------- files

Evt3FileWriter::Evt3FileWriter(const std::string& path, Geometry geometry)
    : path_(path), encoder_(geometry) {
  file_.open(path, std::ios::binary | std::ios::trunc);
  if (!file_) throw std::runtime_error("cannot create " + path);
  const std::string header = make_raw_header(RawEncoding::kEvt3, geometry);
  file_.write(header.data(), static_cast<std::streamsize>(header.size()));
  if (!file_) throw std::runtime_error("cannot write " + path);
}

void Evt3FileWriter::write(std::span<const Event> events, std::span<const TriggerEvent> triggers) {
  buffer_.clear();
  encoder_.encode(events, triggers, buffer_);
  file_.write(reinterpret_cast<const char*>(buffer_.data()),
              static_cast<std::streamsize>(buffer_.size()));
  if (!file_) throw std::runtime_error("cannot write " + path_);
}

void Evt3FileWriter::close() {
  if (!file_.is_open()) return;
  file_.close();
  if (!file_) throw std::runtime_error("cannot close " + path_);
}

Evt3FileWriter::~Evt3FileWriter() {
  try {
    close();
  } catch (...) {  // NOLINT(bugprone-empty-catch): destructors must not throw; close() reports
  }
}

void write_evt3_file(const std::string& path, Geometry geometry, std::span<const Event> events,
                     std::span<const TriggerEvent> triggers) {
  Evt3FileWriter writer(path, geometry);
  constexpr std::size_t kChunk = 1 << 16;
  // Write in pieces to keep the encode buffer small; triggers go with the first piece whose last
  // event is not earlier than them, which preserves the time merge.
  std::size_t j = 0;
  for (std::size_t i = 0; i < events.size(); i += kChunk) {
    const auto piece = events.subspan(i, std::min(kChunk, events.size() - i));
    std::size_t j_end = j;
    const bool last = i + piece.size() == events.size();
    while (j_end < triggers.size() && (last || triggers[j_end].t_us <= piece.back().t_us)) ++j_end;
    writer.write(piece, triggers.subspan(j, j_end - j));
    j = j_end;
  }
  if (j < triggers.size()) writer.write({}, triggers.subspan(j));
  writer.close();
}

}  // namespace mmeloc::event_driver
