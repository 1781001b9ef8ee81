// Writes the fuzzers' seed corpora: small streams made by the encoders (vectors, triggers, a
// clock wrap), handmade headers, and - when the real recordings are present - short slices of them.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "mmeloc/event_driver/evt_encoders.hpp"
#include "mmeloc/event_driver/raw_header.hpp"

namespace ed = mmeloc::event_driver;
namespace fs = std::filesystem;

namespace {

void put(const fs::path& dir, const std::string& name, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(dir);
  std::ofstream out(dir / name, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::uint8_t> slice(const fs::path& path, std::size_t offset, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::vector<std::uint8_t> out(n);
  in.seekg(static_cast<std::streamoff>(offset));
  in.read(reinterpret_cast<char*>(out.data()), static_cast<std::streamsize>(n));
  out.resize(static_cast<std::size_t>(in.gcount()));
  return out;
}

std::vector<ed::Event> scene() {
  std::vector<ed::Event> ev;
  std::int64_t t = 16'770'000;  // crosses the 24-bit wrap at 16'777'216
  for (int k = 0; k < 60; ++k) {
    t += (k % 7) * 300;
    const auto y = static_cast<std::uint16_t>((k * 37) % 480);
    for (int i = 0; i < (k % 5) + 1; ++i) {
      ev.push_back({t, static_cast<std::uint16_t>(100 + i + (k % 3) * 2), y,
                    static_cast<std::uint8_t>(k % 2)});
    }
  }
  return ev;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s OUT_DIR [REAL_DATA_DIR]\n", argv[0]);
    return 1;
  }
  const fs::path out = argv[1];
  const auto events = scene();
  const std::vector<ed::TriggerEvent> triggers = {{16'771'000, 3, 1}, {16'790'000, 3, 0}};

  std::vector<std::uint8_t> evt3 = {0x01};  // the fuzzers' selector byte, then the stream
  ed::Evt3Encoder(ed::Geometry{640, 480}).encode(events, triggers, evt3);
  put(out / "evt3", "scene", evt3);
  std::vector<std::uint8_t> evt2 = {0x01};
  ed::Evt2Encoder(ed::Geometry{640, 480}).encode(events, triggers, evt2);
  put(out / "evt2", "scene", evt2);

  const std::string h3 = ed::make_raw_header(ed::RawEncoding::kEvt3, {640, 480});
  std::vector<std::uint8_t> raw(h3.begin(), h3.end());
  raw.insert(
      raw.end(), evt3.begin() + 1,
      evt3.begin() + std::min<std::ptrdiff_t>(200, static_cast<std::ptrdiff_t>(evt3.size())));
  put(out / "headers", "raw_evt3", raw);
  const std::string old = "% Date 2020-09-25\n% evt 2.0\n% system_ID 21\n";
  put(out / "headers", "raw_old", std::vector<std::uint8_t>(old.begin(), old.end()));
  const std::string dat =
      "% Data file containing Event2D events.\n% Version 2\n% Width 304\n% Height 240\n";
  std::vector<std::uint8_t> datb(dat.begin(), dat.end());
  datb.insert(datb.end(), {0, 8, 5, 0, 0, 0, 7, 0x40, 0, 0x10});
  put(out / "headers", "dat", datb);
  const std::string text =
      "# geometry 640x480\n1 2 3 1\n2,4,5,0\n\n# c\n3\t600\t470\t1\nbad line\n";
  put(out / "text", "lines", std::vector<std::uint8_t>(text.begin(), text.end()));

  if (argc >= 3 && fs::exists(argv[2])) {
    const fs::path real = argv[2];
    auto add = [&](const std::string& rel, const std::string& dir, std::size_t off, std::size_t n,
                   bool selector) {
      if (!fs::exists(real / rel)) return;
      auto bytes = slice(real / rel, off, n);
      if (selector) bytes.insert(bytes.begin(), 0x01);
      put(out / dir, fs::path(rel).filename().string() + "_" + std::to_string(off), bytes);
    };
    add("evt3_gen41_expelliarmus/evt3_sample.raw", "evt3", 166, 4096, true);
    add("evt3_rosbag_event_camera_codecs/DERIVED_payload_1280x720.evt3", "evt3", 0, 4096, true);
    add("evt3_rosbag_event_camera_py/DERIVED_payload_640x480.evt3", "evt3", 0, 4096, true);
    add("evt2_gen3_faery/evt2.raw", "evt2", 166, 4096, true);
    add("evt3_gen41_expelliarmus/evt3_sample.raw", "headers", 0, 400, false);
    add("evt2_gen3_expelliarmus/evt2_sample.raw", "headers", 0, 400, false);
    add("dat_ncars_tonic/sample_ncars.dat", "headers", 0, 400, false);
  }
  return 0;
}
