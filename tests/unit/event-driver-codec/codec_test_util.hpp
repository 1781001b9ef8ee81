// Helpers shared by the event-codec tests: word-level stream builders, whole-stream decoding in
// chosen chunk sizes, temporary files and the location of the real recordings.
#pragma once

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <string>
#include <variant>
#include <vector>

#include "mmeloc/event_driver/decode_counters.hpp"
#include "mmeloc/event_driver/event.hpp"

namespace codec_test {

namespace ed = mmeloc::event_driver;
using ed::VectorSink;

/// Little-endian bytes of 16-bit words (EVT 3.0).
inline std::vector<std::uint8_t> words16(std::initializer_list<std::uint16_t> words) {
  std::vector<std::uint8_t> out;
  for (auto w : words) {
    out.push_back(static_cast<std::uint8_t>(w & 0xFF));
    out.push_back(static_cast<std::uint8_t>(w >> 8));
  }
  return out;
}

/// Little-endian bytes of 32-bit words (EVT 2.0).
inline std::vector<std::uint8_t> words32(std::initializer_list<std::uint32_t> words) {
  std::vector<std::uint8_t> out;
  for (auto w : words) {
    for (int b = 0; b < 4; ++b) out.push_back(static_cast<std::uint8_t>(w >> (8 * b)));
  }
  return out;
}

/// Records events and triggers in the order the sink saw them, and the batch sizes.
struct OrderedSink {
  std::vector<ed::Event> events;
  std::vector<ed::TriggerEvent> triggers;
  std::vector<char> order;  // 'e' per event, 't' per trigger
  std::vector<std::size_t> batches;
  void on_events(std::span<const ed::Event> batch) {
    events.insert(events.end(), batch.begin(), batch.end());
    order.insert(order.end(), batch.size(), 'e');
    batches.push_back(batch.size());
  }
  void on_trigger(const ed::TriggerEvent& t) {
    triggers.push_back(t);
    order.push_back('t');
  }
};

/// Everything a decoder produced, for comparisons between runs.
struct Decoded {
  std::vector<ed::Event> events;
  std::vector<ed::TriggerEvent> triggers;
  std::vector<char> order;
  ed::DecodeCounters counters;
};

inline bool same_counters(const ed::DecodeCounters& a, const ed::DecodeCounters& b) {
  if (a.events != b.events || a.on_events != b.on_events || a.triggers != b.triggers) return false;
  for (std::size_t k = 0; k < ed::kDecodeIssueKinds; ++k) {
    const auto& x = a.issues[k];
    const auto& y = b.issues[k];
    if (x.count != y.count || x.locations != y.locations || x.offsets != y.offsets ||
        x.lines != y.lines) {
      return false;
    }
  }
  return true;
}

/// Decodes @p bytes with a fresh decoder, in chunks of @p chunk bytes (0 = all at once).
template <class Decoder, class Options>
Decoded decode_chunked(const std::vector<std::uint8_t>& bytes, const Options& options,
                       std::size_t chunk = 0) {
  Decoder decoder(options);
  OrderedSink sink;
  if (chunk == 0) chunk = bytes.size() == 0 ? 1 : bytes.size();
  for (std::size_t i = 0; i < bytes.size(); i += chunk) {
    decoder.decode(bytes.data() + i, std::min(chunk, bytes.size() - i), sink);
  }
  decoder.finish(sink);
  EXPECT_EQ(decoder.counters().events, sink.events.size());
  EXPECT_EQ(decoder.counters().triggers, sink.triggers.size());
  return Decoded{std::move(sink.events), std::move(sink.triggers), std::move(sink.order),
                 decoder.counters()};
}

/// The real recordings, resolved beside the source tree as CI lays them out.
inline std::filesystem::path real_data_dir() {
  return std::filesystem::path(MMELOC_SOURCE_DIR) / ".." / "shared" / "data" / "real";
}

inline std::vector<std::uint8_t> read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)),
                                   std::istreambuf_iterator<char>());
}

/// A file under the test's own temporary directory, removed with the fixture.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = std::filesystem::temp_directory_path() /
           (std::string("mmeloc_evt_") + info->test_suite_name() + "_" + info->name());
    std::filesystem::remove_all(dir_);
    std::filesystem::create_directories(dir_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] std::filesystem::path path(const std::string& name) const { return dir_ / name; }
  std::filesystem::path write(const std::string& name,
                              const std::vector<std::uint8_t>& bytes) const {
    const auto p = path(name);
    std::ofstream out(p, std::ios::binary);
    out.write(reinterpret_cast<const char*>(bytes.data()),
              static_cast<std::streamsize>(bytes.size()));
    return p;
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    return write(name, std::vector<std::uint8_t>(text.begin(), text.end()));
  }

 private:
  std::filesystem::path dir_;
};

inline std::vector<std::uint8_t> concat(std::vector<std::uint8_t> a,
                                        const std::vector<std::uint8_t>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

inline std::vector<std::uint8_t> bytes_of(const std::string& s) {
  return std::vector<std::uint8_t>(s.begin(), s.end());
}

}  // namespace codec_test
