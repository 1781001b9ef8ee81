// Writes the seed corpora of the radar parser fuzz targets: UART streams made by the writer (and
// the real capture when present), the shipped .cfg and variants of it.
//   mmeloc_radar_fuzz_seeds OUT_DIR SOURCE_DIR REAL_DATA_DIR
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "mmeloc/radar_driver/uart_tlv_writer.hpp"

using namespace mmeloc::radar_driver;
namespace fs = std::filesystem;

namespace {

void write(const fs::path& p, const std::vector<std::uint8_t>& prefix,
           const std::vector<std::uint8_t>& bytes) {
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(prefix.data()),
            static_cast<std::streamsize>(prefix.size()));
  out.write(reinterpret_cast<const char*>(bytes.data()),
            static_cast<std::streamsize>(bytes.size()));
}

std::vector<std::uint8_t> read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s OUT_DIR SOURCE_DIR REAL_DATA_DIR\n", argv[0]);
    return 2;
  }
  const fs::path out = argv[1], src = argv[2], real = argv[3];
  fs::create_directories(out / "uart");
  fs::create_directories(out / "cfg");
  // The UART target reads two control bytes first (chunk size, limits).
  const std::vector<std::uint8_t> ctl_small{7, 0}, ctl_one{0, 0}, ctl_tight{31, 3};

  std::vector<std::uint8_t> run;
  for (std::uint32_t fn = 1; fn <= 6; ++fn) {
    RadarFrame f;
    f.frame_number = fn;
    for (std::uint32_t k = 0; k < fn % 4; ++k) {
      RadarPoint p;
      p.x = 0.1f * k;
      p.y = -0.2f * k;
      p.z = 1.0f + k;
      p.range = p.z;
      p.doppler = 0.5f;
      p.snr_db = 12.3f;
      p.noise_db = 60.0f;
      f.points.push_back(p);
    }
    if (fn == 2) f.range_profile_q9 = {1, 2, 3, 4};
    if (fn == 3) f.stats = RadarStats{1, 2, 3, 4, 5, 6};
    if (fn == 4) f.temperature = RadarTemperature{};
    append_uart_packet(f, run);
    write(out / "uart" / ("frame_" + std::to_string(fn) + ".bin"), ctl_small, write_uart_packet(f));
  }
  write(out / "uart" / "run.bin", ctl_one, run);
  write(out / "uart" / "run_tight.bin", ctl_tight, run);
  std::vector<std::uint8_t> corrupt = run;
  corrupt.insert(corrupt.begin() + 70, {0xde, 0xad, 0x02, 0x01, 0x04});
  corrupt[12 + 64] ^= 0x40;
  write(out / "uart" / "corrupt.bin", ctl_small, corrupt);
  const fs::path cap =
      real / "ti_uart_xwr68xx_ti_toolbox" / "xwr68xx_processed_stream_2019_12_04T21_44_51_663.dat";
  if (fs::exists(cap)) {
    std::vector<std::uint8_t> bytes = read(cap);
    bytes.resize(std::min<std::size_t>(bytes.size(), 8192));
    write(out / "uart" / "real_head.bin", ctl_small, bytes);
  }

  const std::vector<std::uint8_t> cfg = read(src / "config" / "radar" / "iwr1843_200hz.cfg");
  write(out / "cfg" / "iwr1843_200hz.cfg", {}, cfg);
  std::string text(cfg.begin(), cfg.end());
  const auto at = text.find("frameCfg 0 2 16 0 5 1 0");
  if (at != std::string::npos) {
    std::string broken = text;
    broken.replace(at, 23, "frameCfg 0 3 16 0 2 1 0");
    write(out / "cfg" / "broken.cfg", {}, std::vector<std::uint8_t>(broken.begin(), broken.end()));
  }
  const std::string minimal =
      "channelCfg 15 7 0\nadcCfg 2 1\nprofileCfg 0 60 7 5 40 0 0 60 1 128 4000 0 0 30\n"
      "chirpCfg 0 1 0 0 0 0 0 1\nframeCfg 0 1 8 0 10 1 0\n";
  write(out / "cfg" / "minimal.cfg", {}, std::vector<std::uint8_t>(minimal.begin(), minimal.end()));
  return 0;
}
